// The application behind the HTTP API (/v1, JSON): routes a plain request to its handler
// and returns a plain response. No sockets and no Beast here, so every endpoint is tested
// by calling handle() (tests/daemon/api_handler_test.cpp).
#pragma once

#include <array>
#include <atomic>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include <optional>

#include "http/access_list.hpp"
#include "http/http_message.hpp"
#include "http/request_target.hpp"
#include "jobs/job_service.hpp"
#include "store/audit_log.hpp"

namespace granlab::daemon {

struct ApiInfo {
  std::string version;  // granlabd's
  std::string database;
  // When not empty, every request but GET /v1/health and /v1/openapi.json must carry
  // "Authorization: Bearer <token>".
  std::string token;
  bool public_reads = false;  // with a token: GETs are served without it
  // Named tokens with roles (the token file); when unset, `token` alone is one admin.
  std::optional<AccessList> access;
};

class ApiHandler {
 public:
  ApiHandler(JobService& service, JobStore& jobs, SeriesStore& series, Database& db, ApiInfo info);

  HttpResponse handle(const HttpRequest& request);

  // What a matched route's handler gets: the request, its parsed target, the {id} (0: none).
  struct Call {
    const HttpRequest& request;
    const RequestTarget& target;
    const Caller& caller;  // who asks (http/access_list.hpp)
    std::int64_t id = 0;
    std::int64_t k = 0;  // a {k} segment: an index from 0
  };
  // The one route table: dispatch reads it, and a test checks it against openapi.json.
  struct Route {
    const char* method;
    const char* pattern;  // "/v1/jobs/{id}": {id} takes a positive integer, {k} one from 0
    HttpResponse (*handler)(ApiHandler&, const Call&);
    bool open = false;  // served without the bearer token (health checks, the API description)
    // The role it needs (with a token configured): read for GETs, submit for POSTs; admin for
    // what touches every user's data.
    std::optional<Role> needs = std::nullopt;
    // Recorded in the audit log under this action, refusals included (store/audit_log.hpp).
    const char* audit = nullptr;
  };
  static const std::vector<Route>& routes();

  // Responses by status class since start (index 2 = 2xx ...), for /metrics.
  std::array<std::int64_t, 6> responses_by_class() const;

 private:
  using Params = std::vector<std::int64_t>;  // the {id}s of the matched pattern
  HttpResponse dispatch(const HttpRequest& req, const RequestTarget& t);
  HttpResponse health();
  HttpResponse metrics();
  HttpResponse openapi();
  HttpResponse presets();
  HttpResponse submit(const HttpRequest& req, const Caller& caller);
  HttpResponse list_jobs(const RequestTarget& t, const Caller& caller);
  HttpResponse get_job(std::int64_t id);
  HttpResponse cancel_job(std::int64_t id, const Caller& caller);
  HttpResponse job_result(std::int64_t id);
  HttpResponse job_runs(std::int64_t id);
  HttpResponse job_events(std::int64_t id, const RequestTarget& t, bool wait_expired);
  HttpResponse get_run(std::int64_t id);
  HttpResponse run_series(std::int64_t id, const RequestTarget& t);
  HttpResponse run_frames(std::int64_t id);
  HttpResponse run_frame(std::int64_t id, std::int64_t k, const RequestTarget& t);
  HttpResponse backup();
  HttpResponse prune(const HttpRequest& req);
  HttpResponse audit_entries(const RequestTarget& t);
  // The answer of an audited route, as its audit entry (http/api_audit.cpp).
  void record(const char* action, const Call& call, const HttpResponse& r);

  JobService& service_;
  JobStore& jobs_;
  SeriesStore& series_;
  Database& db_;
  ApiInfo info_;
  AccessList access_;
  AuditLog audit_;
  std::array<std::atomic<std::int64_t>, 6> responses_{};
  static constexpr std::size_t kEndedJobsKept = 4096;
  std::mutex ended_mutex_;
  std::unordered_map<std::int64_t, std::string> ended_jobs_;  // bodies of ended jobs
};

}  // namespace granlab::daemon
