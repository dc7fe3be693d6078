#include "http/http_server.hpp"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <utility>
#include <vector>

#include <spdlog/spdlog.h>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "http/beast_request.hpp"
#include "http/problem_response.hpp"

namespace granlab::daemon {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

namespace {

// One connection: read, handle, write, repeat while keep-alive. All on one strand.
class Session : public std::enable_shared_from_this<Session> {
 public:
  // `live` counts the sessions; a session opened over opt.max_connections only says 429.
  Session(tcp::socket socket, const HttpServer::Handler& handler, const HttpServerOptions& opt,
          std::atomic<int>& live)
      : stream_(std::move(socket)),
        timer_(stream_.get_executor()),
        handler_(handler),
        opt_(opt),
        live_(live),
        over_limit_(live.fetch_add(1) >= opt.max_connections) {}
  // A session still waiting when the server stops: its wake must not outlive it.
  ~Session() {
    stop_waiting();
    live_.fetch_sub(1);
  }

  void run() {
    asio::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read(); });
  }

 private:
  void read() {
    parser_.emplace();
    parser_->body_limit(opt_.body_limit);
    stream_.expires_after(std::chrono::seconds(over_limit_ ? 2 : opt_.read_timeout_seconds));
    http::async_read(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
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

  void respond() {
    HttpResponse r;
    try {
      r = handler_(request_);
    } catch (const std::exception& e) {
      // The handler answers every error itself; this is the last line, so an I/O thread
      // never dies of one.
      spdlog::error("request {} {}: {}", request_.method, request_.target, e.what());
      r = handler_failure();
    }
    if (r.retry_until) return wait(r);
    write(r);
  }

  // A long poll with nothing to say yet: asked again when its job changes (the wake cancels
  // the timer) and once at the first answer's deadline, never on a timer of its own.
  void wait(const HttpResponse& r) {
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
    auto res = std::make_shared<http::response<http::string_body>>();
    res->version(version_);
    res->result(static_cast<http::status>(r.status));
    res->set(http::field::server, "granlabd");
    res->set(http::field::content_type, r.content_type);
    for (const auto& [k, v] : r.headers) res->set(k, v);
    res->keep_alive(keep_alive_);
    res->body() = r.body;
    res->prepare_payload();
    stream_.expires_after(std::chrono::seconds(opt_.read_timeout_seconds));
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
  const HttpServerOptions& opt_;
  std::atomic<int>& live_;
  const bool over_limit_;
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
  asio::io_context ioc;
  tcp::acceptor acceptor{asio::make_strand(ioc)};
  asio::steady_timer accept_backoff{acceptor.get_executor()};
  std::vector<std::thread> threads;
  std::atomic<int> sessions{0};
  bool stopped = false;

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
      std::make_shared<Session>(std::move(s), handler, opt, sessions)->run();
      accept();
    });
  }
};

HttpServer::HttpServer(const HttpServerOptions& options, Handler handler)
    : impl_(std::make_unique<Impl>()) {
  impl_->opt = options;
  impl_->handler = std::move(handler);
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
  // Replies being written get a moment; then the I/O threads end.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  impl_->ioc.stop();
  for (auto& t : impl_->threads)
    if (t.joinable()) t.join();
}

}  // namespace granlab::daemon
