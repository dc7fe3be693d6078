// The audit log's two ends in the API: what an audited route's answer is recorded as, and
// GET /v1/admin/audit, which reads it back (admin only; store/audit_log.hpp).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>

#include "http/api_handler.hpp"
#include "http/json_response.hpp"
#include "http/problem_response.hpp"

namespace granlab::daemon {

namespace {

nlohmann::json body_json(const std::string& text) {
  return nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
}

// What the entry says of an answer: the facts of a success, the reason of a refusal.
nlohmann::json audit_detail(const std::string& action, const HttpRequest& req,
                            const HttpResponse& r) {
  if (r.status >= 300) {
    const nlohmann::json p = body_json(r.body);
    std::string why = p.is_object() ? p.value("detail", p.value("title", "")) : "";
    if (why.size() > 1000) why = why.substr(0, 1000) + "...";
    return {{"error", why}};
  }
  const nlohmann::json j = r.body_file.empty() ? body_json(r.body) : nlohmann::json();
  if (action == "submit" || action == "cancel") {
    nlohmann::json d = {{"kind", j.value("kind", "")}, {"owner", j.value("owner", "")}};
    if (j.contains("progress")) d["runs_planned"] = j["progress"].value("runs_planned", 0);
    return d;
  }
  if (action == "prune") {
    nlohmann::json d = j;
    const nlohmann::json asked = body_json(req.body);
    if (asked.is_object()) d["samples_older_than_seconds"] = asked["samples_older_than_seconds"];
    return d;
  }
  if (action == "backup") {
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(r.body_file, ec);
    return {{"bytes", ec ? 0 : std::int64_t(bytes)}};
  }
  return nlohmann::json::object();
}

std::string audit_target(const std::string& action, const ApiHandler::Call& call,
                         const HttpResponse& r) {
  if (action == "submit") {
    const nlohmann::json j = r.status < 300 ? body_json(r.body) : nlohmann::json();
    return j.is_object() && j.contains("id") ? "job " + j["id"].dump() : "a new job";
  }
  if (action == "cancel") return "job " + std::to_string(call.id);
  if (action == "prune") return "samples of ended runs";
  return "database";
}

}  // namespace

void ApiHandler::record(const char* action, const Call& call, const HttpResponse& r) {
  AuditEntry e;
  e.user = call.caller.name;
  e.role = to_string(call.caller.role);
  e.action = action;
  e.target = audit_target(action, call, r);
  e.status = r.status;
  e.detail = audit_detail(action, call.request, r)
                 .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  try {
    audit_.append(std::move(e));
  } catch (const std::exception& ex) {
    // The action itself has happened (or been refused) and is answered; the log says so.
    spdlog::error("audit log: the {} by {} ({}) could not be recorded: {}", action,
                  call.caller.name, r.status, ex.what());
  }
}

HttpResponse ApiHandler::audit_entries(const RequestTarget& t) {
  std::vector<FieldError> errors;
  AuditFilter f;
  if (auto v = int_param(t, "limit", 1, 1000, 100, errors)) f.limit = int(*v);
  if (auto v = int_param(t, "before", 1, INT64_MAX, 0, errors)) f.before_id = *v;
  if (auto it = t.query.find("user"); it != t.query.end()) f.user = it->second;
  if (auto it = t.query.find("action"); it != t.query.end()) {
    static const std::vector<std::string> actions = {"submit", "cancel", "prune", "backup"};
    if (std::find(actions.begin(), actions.end(), it->second) == actions.end())
      errors.push_back({"action", "\"" + it->second + "\"", "submit, cancel, prune or backup"});
    f.action = it->second;
  }
  for (const auto& [key, v] : t.query)
    if (key != "limit" && key != "before" && key != "user" && key != "action")
      errors.push_back(
          {key, "\"" + v + "\"", "not a parameter here (limit, before, user, action)"});
  if (!errors.empty()) return validation_problem(422, "invalid input", errors);
  const auto entries = audit_.entries(f);
  nlohmann::json list = nlohmann::json::array();
  for (const AuditEntry& e : entries)
    list.push_back({{"id", e.id},
                    {"time", e.time},
                    {"user", e.user},
                    {"role", e.role},
                    {"action", e.action},
                    {"target", e.target},
                    {"status", e.status},
                    {"detail", body_json(e.detail)}});
  nlohmann::json body = {{"entries", list}};
  if (int(entries.size()) == f.limit) {
    std::string next = "/v1/admin/audit?limit=" + std::to_string(f.limit) +
                       "&before=" + std::to_string(entries.back().id);
    if (f.user) next += "&user=" + *f.user;
    if (f.action) next += "&action=" + *f.action;
    body["next"] = next;
  } else {
    body["next"] = nullptr;
  }
  return json_response(200, body);
}

}  // namespace granlab::daemon
