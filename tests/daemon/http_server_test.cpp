// The HTTP server's threads: the handler runs on threads of its own, so a slow answer does not
// hold up another connection on the one I/O thread; and stop() drains: a request in flight is
// answered, an idle keep-alive connection is closed at once, not at its read timeout.
#include "http/http_server.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <thread>

#include "http_get.hpp"

namespace granlab::daemon {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_elapsed_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

HttpResponse answer(const HttpRequest& r) {
  if (r.target == "/slow") std::this_thread::sleep_for(std::chrono::milliseconds(600));
  HttpResponse out;
  out.body = "{\"target\":\"" + r.target + "\"}";
  return out;
}

// A connection that sends nothing: the server sees an idle keep-alive client.
int idle_connection(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  return fd;
}

TEST(HttpServer, ASlowHandlerDoesNotHoldTheIoThread) {
  HttpServerOptions o{"127.0.0.1", 0, 1};  // one I/O thread
  o.handler_threads = 2;
  HttpServer server(o, answer);
  server.start();
  auto slow =
      std::async(std::launch::async, [&] { return test::http_get(server.port(), "/slow"); });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the slow one is being handled
  const auto t0 = Clock::now();
  const auto fast = test::http_get(server.port(), "/fast");
  const double fast_seconds = seconds_elapsed_since(t0);
  EXPECT_EQ(fast.status, 200);
  EXPECT_EQ(fast.body, "{\"target\":\"/fast\"}");
  // Handled on the I/O thread it would wait for the slow one's remaining 0.5 s.
  EXPECT_LT(fast_seconds, 0.3);
  EXPECT_EQ(slow.get().status, 200);
  server.stop();
}

TEST(HttpServer, StopAnswersWhatIsInFlightAndClosesIdleConnections) {
  HttpServerOptions o{"127.0.0.1", 0, 1};
  o.read_timeout_seconds = 30;
  HttpServer server(o, answer);
  server.start();
  const int idle = idle_connection(server.port());
  auto slow =
      std::async(std::launch::async, [&] { return test::http_get(server.port(), "/slow"); });
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  const auto t0 = Clock::now();
  server.stop();
  const double stop_seconds = seconds_elapsed_since(t0);
  const auto reply = slow.get();
  EXPECT_EQ(reply.status, 200);  // answered, not cut off
  EXPECT_EQ(reply.body, "{\"target\":\"/slow\"}");
  EXPECT_GE(stop_seconds, 0.3);  // it waited for that answer
  EXPECT_LT(stop_seconds, 5.0);  // and not for the idle connection's 30 s read timeout
  char byte;
  EXPECT_EQ(::recv(idle, &byte, 1, 0), 0);  // closed by the server
  ::close(idle);
}

}  // namespace
}  // namespace granlab::daemon
