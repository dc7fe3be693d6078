// The HTTP/1.1 server: a listener that accepts connections and a session per connection that
// reads a request, asks the API handler, and writes the reply (keep-alive, body limit, read
// and write timeouts). The I/O threads only read and write: the handler (SQLite, planning a
// job) runs on threads of its own, so a slow answer never holds up another connection's bytes.
// Beast lives only in http_server.cpp; this header is Beast-free.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "http/http_message.hpp"

namespace granlab::daemon {

struct HttpServerOptions {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 8765;  // 0: an ephemeral port (see HttpServer::port)
  int threads = 2;            // I/O threads
  int handler_threads = 2;    // the API handler's threads (SQLite reads and writes, planning)
  // stop(): how long requests in flight may take to be answered before the server goes.
  int drain_seconds = 10;
  std::size_t body_limit = 1 << 20;  // bytes
  int read_timeout_seconds = 30;
  // Connections served at once; one more is read, answered 429 with Retry-After and closed
  // (in at most 2 s), so a crowd of clients costs the others nothing but a retry.
  int max_connections = 512;
};

class HttpServer {
 public:
  using Handler = std::function<HttpResponse(const HttpRequest&)>;
  // Binds and listens at once (throws std::runtime_error naming the address when it can't).
  HttpServer(const HttpServerOptions& options, Handler handler);
  ~HttpServer();
  std::uint16_t port() const;  // the bound port
  void start();                // the I/O threads
  // Stops accepting, closes idle connections, answers waiting long polls now, lets requests
  // in flight be answered (drain_seconds at most), then stops the threads.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granlab::daemon
