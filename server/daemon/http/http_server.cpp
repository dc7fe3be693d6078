#include "http/http_server.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include <spdlog/spdlog.h>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/thread_pool.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include "http/beast_request.hpp"
#include "http/problem_response.hpp"

namespace granlab::daemon {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

namespace {

// The open sessions, counted, so that stop() waits for them to end instead of guessing.
struct SessionCount {
  std::atomic<int> n{0};
  std::mutex m;
  std::condition_variable ended;
  void leave() {
    std::lock_guard lock(m);
    n.fetch_sub(1);
    ended.notify_all();
  }
};

// One connection: read, handle (on the handler threads), write, repeat while keep-alive. Its
// I/O on one strand.
class Session : public std::enable_shared_from_this<Session> {
 public:
  // A session opened over opt.max_connections only says 429.
  Session(tcp::socket socket, const HttpServer::Handler& handler, asio::thread_pool& handlers,
          const HttpServerOptions& opt, SessionCount& live, const std::atomic<bool>& draining)
      : stream_(std::move(socket)),
        timer_(stream_.get_executor()),
        handler_(handler),
        handlers_(handlers),
        opt_(opt),
        live_(live),
        draining_(draining),
        over_limit_(live.n.fetch_add(1) >= opt.max_connections) {}
  // A session still waiting when the server stops: its wake must not outlive it.
  ~Session() {
    stop_waiting();
    live_.leave();
  }

  void run() {
    asio::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read(); });
  }

  // The server stops: an idle connection closes now, a long poll answers with what it has, a
  // request being handled is answered and its connection then closed.
  void drain() {
    asio::dispatch(stream_.get_executor(), [self = shared_from_this()] {
      self->keep_alive_ = false;
      if (self->phase_ == Phase::reading) {
        self->drained_ = true;
        beast::error_code ec;
        self->stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
        self->stream_.cancel();
      } else if (self->phase_ == Phase::waiting) {
        self->deadline_ = std::chrono::steady_clock::now();
        self->timer_.cancel();
      }
    });
  }

 private:
  enum class Phase { reading, handling, waiting, writing };

  void read() {
    phase_ = Phase::reading;
    if (draining_.load()) return close();
    parser_.emplace();
    parser_->body_limit(opt_.body_limit);
    stream_.expires_after(std::chrono::seconds(over_limit_ ? 2 : opt_.read_timeout_seconds));
    http::async_read(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (drained_) return;  // closed by drain() while this read's end was queued
    if (ec == http::error::end_of_stream) return close();
    if (ec == beast::error::timeout || ec == asio::error::connection_reset ||
        ec == asio::error::eof || ec == asio::error::operation_aborted)
      return;  // the stream closes with the session
    if (ec) {
      // A request Beast cannot read (too large, bad target, bad header): say so, then close.
      keep_alive_ = false;
      return write(parse_failure(ec, opt_.body_limit));
    }
    const auto& msg = parser_->get();
    if (auto refused = to_http_request(msg, request_)) {
      keep_alive_ = false;
      return write(*refused);
    }
    keep_alive_ = msg.keep_alive();
    version_ = msg.version();
    deadline_.reset();
    if (over_limit_) {
      keep_alive_ = false;
      return write(too_many_connections(opt_.max_connections));
    }
    respond();
  }

  // The handler on its own threads; its answer back on this session's strand. The request is
  // the session's alone meanwhile (nothing on the strand touches it until the answer).
  void respond() {
    phase_ = Phase::handling;
    // The guard is work of the I/O context: without it, once the acceptor has closed, run()
    // could return while the answer is still being made.
    asio::post(handlers_, [self = shared_from_this(),
                           work = asio::make_work_guard(stream_.get_executor())] {
      auto r = std::make_shared<HttpResponse>();
      try {
        *r = self->handler_(self->request_);
      } catch (const std::exception& e) {
        // The handler answers every error itself; this is the last line, so a handler
        // thread never dies of one.
        spdlog::error("request {} {}: {}", self->request_.method, self->request_.target, e.what());
        *r = handler_failure();
      }
      asio::post(self->stream_.get_executor(), [self, r] {
        if (r->retry_until) {
          if (!self->draining_.load()) return self->wait(*r);
          // Stopping: a long poll is asked once more as expired, for its final answer.
          self->request_.wait_expired = true;
          return self->respond();
        }
        self->write(*r);
      });
    });
  }

  // A long poll with nothing to say yet: asked again when its job changes (the wake cancels
  // the timer) and once at the first answer's deadline, never on a timer of its own.
  void wait(const HttpResponse& r) {
    phase_ = Phase::waiting;
    if (!deadline_) deadline_ = r.retry_until;
    timer_.expires_at(*deadline_);
    const std::uint64_t generation = ++wait_generation_;
    if (r.subscribe)
      // The wake runs on a worker thread under JobChanges' lock: it only posts to the
      // session's executor and takes its strong reference there, so the session is never
      // destroyed (nor forget() re-entered) on the worker. granlabd stops the job service
      // before it destroys the server, so the executor outlives every wake.
      unsubscribe_ = r.subscribe([weak = weak_from_this(), ex = stream_.get_executor(),
                                  generation] {
        asio::post(ex, [weak, generation] {
          const auto self = weak.lock();
          // A wake of an earlier wait must not cut the next one short.
          if (self && self->wait_generation_ == generation) self->timer_.cancel();
        });
      });
    timer_.async_wait([self = shared_from_this()](beast::error_code) {
      self->stop_waiting();
      if (std::chrono::steady_clock::now() >= *self->deadline_) self->request_.wait_expired = true;
      self->respond();
    });
  }

  void stop_waiting() {
    ++wait_generation_;
    if (unsubscribe_) std::exchange(unsubscribe_, nullptr)();
  }

  void write(const HttpResponse& r) {
    phase_ = Phase::writing;
    if (draining_.load()) keep_alive_ = false;
    if (!r.body_file.empty()) return write_file(r);
    auto res = std::make_shared<http::response<http::string_body>>();
    res->body() = r.body;
    send(std::move(res), r, std::chrono::seconds(opt_.read_timeout_seconds));
  }

  // A body from a file: opened, its name removed (nothing is left behind whatever becomes of
  // the connection), streamed by Beast.
  void write_file(const HttpResponse& r) {
    auto res = std::make_shared<http::response<http::file_body>>();
    beast::error_code ec;
    res->body().open(r.body_file.c_str(), beast::file_mode::scan, ec);
    std::remove(r.body_file.c_str());
    if (ec) {
      HttpResponse failed;
      failed.status = 500;
      failed.content_type = "application/problem+json";
      failed.body = nlohmann::json{{"title", "internal error"},
                                   {"status", 500},
                                   {"detail", "cannot read " + r.body_file + ": " + ec.message()}}
                        .dump();
      return write(failed);
    }
    // One deadline covers the whole write, and a backup of a few GB takes longer than a JSON
    // reply: twenty read timeouts (10 min by default).
    send(std::move(res), r, std::chrono::seconds(20 * opt_.read_timeout_seconds));
  }

  // The status and headers of `r` on `res` (its body set), then written; the next request is
  // read after it unless the connection closes.
  template <class Body>
  void send(std::shared_ptr<http::response<Body>> res, const HttpResponse& r,
            std::chrono::seconds deadline) {
    res->version(version_);
    res->result(static_cast<http::status>(r.status));
    res->set(http::field::server, "granlabd");
    res->set(http::field::content_type, r.content_type);
    for (const auto& [k, v] : r.headers) res->set(k, v);
    res->keep_alive(keep_alive_);
    res->prepare_payload();
    stream_.expires_after(deadline);
    http::async_write(stream_, *res,
                      [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
                        if (ec) return;
                        if (!self->keep_alive_) return self->close();
                        self->read();
                      });
  }

  void close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  }

  beast::tcp_stream stream_;
  asio::steady_timer timer_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  const HttpServer::Handler& handler_;
  asio::thread_pool& handlers_;
  const HttpServerOptions& opt_;
  SessionCount& live_;
  const std::atomic<bool>& draining_;
  const bool over_limit_;
  Phase phase_ = Phase::reading;
  bool drained_ = false;  // drain() closed it while it read
  HttpRequest request_;
  bool keep_alive_ = true;
  unsigned version_ = 11;
  std::optional<std::chrono::steady_clock::time_point> deadline_;
  std::uint64_t wait_generation_ = 0;
  HttpResponse::Unsubscribe unsubscribe_;
};

}  // namespace

struct HttpServer::Impl {
  HttpServerOptions opt;
  Handler handler;
  // Before the io_context: sessions its queue still holds when it is destroyed use them.
  SessionCount sessions;
  std::atomic<bool> draining{false};
  std::unique_ptr<asio::thread_pool> handlers;
  asio::io_context ioc;
  tcp::acceptor acceptor{asio::make_strand(ioc)};
  asio::steady_timer accept_backoff{acceptor.get_executor()};
  std::vector<std::thread> threads;
  std::mutex open_mutex;
  std::vector<std::weak_ptr<Session>> open;  // for stop() to drain; pruned as they end
  bool stopped = false;

  void track(const std::shared_ptr<Session>& s) {
    std::lock_guard lock(open_mutex);
    std::erase_if(open, [](const std::weak_ptr<Session>& w) { return w.expired(); });
    open.push_back(s);
  }

  void accept() {
    acceptor.async_accept(asio::make_strand(ioc), [this](beast::error_code ec, tcp::socket s) {
      if (ec == asio::error::operation_aborted || !acceptor.is_open()) return;
      if (ec) {
        // Out of file descriptors and the like: log, wait a little (not to spin a core on a
        // condition that lasts), keep accepting.
        spdlog::warn("accept failed: {}; retrying in 100 ms", ec.message());
        accept_backoff.expires_after(std::chrono::milliseconds(100));
        accept_backoff.async_wait([this](beast::error_code) {
          if (acceptor.is_open()) accept();
        });
        return;
      }
      auto session =
          std::make_shared<Session>(std::move(s), handler, *handlers, opt, sessions, draining);
      track(session);
      session->run();
      accept();
    });
  }
};

HttpServer::HttpServer(const HttpServerOptions& options, Handler handler)
    : impl_(std::make_unique<Impl>()) {
  impl_->opt = options;
  impl_->handler = std::move(handler);
  impl_->handlers = std::make_unique<asio::thread_pool>(std::max(1, options.handler_threads));
  beast::error_code ec;
  const auto address = asio::ip::make_address(options.bind, ec);
  if (ec) throw std::runtime_error("bind address '" + options.bind + "': " + ec.message());
  const tcp::endpoint ep(address, options.port);
  auto& a = impl_->acceptor;
  a.open(ep.protocol(), ec);
  if (!ec) a.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) a.bind(ep, ec);
  if (!ec) a.listen(asio::socket_base::max_listen_connections, ec);
  if (ec)
    throw std::runtime_error("cannot listen on " + options.bind + ":" +
                             std::to_string(options.port) + ": " + ec.message());
}

HttpServer::~HttpServer() {
  stop();
}

std::uint16_t HttpServer::port() const {
  return impl_->acceptor.local_endpoint().port();
}

void HttpServer::start() {
  impl_->accept();
  for (int i = 0; i < std::max(1, impl_->opt.threads); ++i)
    impl_->threads.emplace_back([this] { impl_->ioc.run(); });
}

void HttpServer::stop() {
  if (impl_->stopped) return;
  impl_->stopped = true;
  asio::post(impl_->acceptor.get_executor(), [this] {
    beast::error_code ec;
    impl_->acceptor.close(ec);
  });
  impl_->draining = true;
  // The I/O threads stay until the sessions have drained, even with nothing left to do.
  auto work = asio::make_work_guard(impl_->ioc);
  std::vector<std::shared_ptr<Session>> open;
  {
    std::lock_guard lock(impl_->open_mutex);
    for (const auto& w : impl_->open)
      if (auto s = w.lock()) open.push_back(std::move(s));
    impl_->open.clear();
  }
  for (const auto& s : open) s->drain();
  open.clear();  // the sessions' own handlers hold them now
  // Every connection answered and closed, or the drain's deadline (a client that does not
  // read its answer); the I/O threads have not started when start() was never called.
  if (!impl_->threads.empty()) {
    std::unique_lock lock(impl_->sessions.m);
    if (!impl_->sessions.ended.wait_for(lock, std::chrono::seconds(impl_->opt.drain_seconds),
                                        [this] { return impl_->sessions.n.load() == 0; }))
      spdlog::warn("stopping with {} connections not yet closed after {} s",
                   impl_->sessions.n.load(), impl_->opt.drain_seconds);
  }
  work.reset();
  impl_->ioc.stop();
  for (auto& t : impl_->threads)
    if (t.joinable()) t.join();
  impl_->handlers->join();
}

}  // namespace granlab::daemon
