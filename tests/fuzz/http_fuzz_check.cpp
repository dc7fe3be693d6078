#include "http_fuzz_check.hpp"

#include <cstdio>
#include <cstdlib>

#include <spdlog/spdlog.h>

#include "../daemon/daemon_test_support.hpp"
#include "http/api_handler.hpp"
#include "http/raw_request.hpp"

namespace granlab::fuzz {

namespace {

using namespace granlab::daemon;

// One server for the whole fuzzing process. No run ever starts: the queue takes none
// (limits.queued_runs = 0), so a valid submission is read, validated and planned in full and
// then answered 429, and the fuzzer stays fast.
struct Server {
  test::TempDatabase tmp;
  Database db{tmp.path()};
  JobStore jobs{db};
  SeriesStore series{db};
  JobService service{jobs, series, pool_executor(1), no_queue()};
  ApiHandler api{service, jobs, series, db, {"fuzz", tmp.path(), ""}};
  static JobLimits no_queue() {
    JobLimits l;
    l.max_queued_runs = 0;
    return l;
  }
};

Server& server() {
  static Server* s = [] {
    spdlog::set_level(spdlog::level::off);
    return new Server;  // lives as long as the process: the fuzzer never returns
  }();
  return *s;
}

[[noreturn]] void broken(const char* why, const HttpResponse& r) {
  std::fprintf(stderr, "http fuzz property broken: %s (status %d, %s)\n%.400s\n", why, r.status,
               r.content_type.c_str(), r.body.c_str());
  std::abort();
}

}  // namespace

void check_http_request(std::string_view bytes) {
  Server& s = server();
  const auto answer =
      answer_raw_request(bytes, [&](const HttpRequest& r) { return s.api.handle(r); });
  if (!answer) return;
  const HttpResponse& r = *answer;
  if (r.status < 200 || r.status > 599) broken("status out of range", r);
  if (r.status == 500) broken("internal error", r);
  if (r.status < 400) return;
  if (r.content_type != "application/problem+json") broken("an error that is not problem+json", r);
  nlohmann::json body;
  try {
    body = nlohmann::json::parse(r.body);
  } catch (const std::exception&) {
    broken("a problem body that is not JSON", r);
  }
  if (!body.is_object() || body.value("status", 0) != r.status || !body.contains("title"))
    broken("a problem body without its status and title", r);
}

}  // namespace granlab::fuzz
