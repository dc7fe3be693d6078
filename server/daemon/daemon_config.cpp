#include "daemon_config.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cstdlib>
#include <thread>

#include "config/config_comment.hpp"
#include "pool/run_pool.hpp"
#include "scene/field_error.hpp"
#include "scene/json_object_reader.hpp"
#include "slurm/slurm_executor.hpp"

namespace granlab::daemon {

int DaemonConfig::resolved_workers() const {
  if (workers > 0) return workers;
  return std::max(1, int(std::thread::hardware_concurrency()));
}

ExecutorFactory DaemonConfig::executor_factory() const {
  if (executor == "slurm") return slurm_executor(slurm);
  return pool_executor(resolved_workers());
}

void apply_config_json(DaemonConfig& c, const nlohmann::json& j, const std::string& source) {
  std::vector<FieldError> errors;
  JsonObjectReader r(j, "", errors);
  if (r.has("bind")) r.string("bind", c.bind);
  if (r.has("port")) r.integer("port", c.port);
  if (r.has("database")) r.string("database", c.database);
  if (r.has("workers")) r.integer("workers", c.workers);
  if (r.has("http_threads")) r.integer("http_threads", c.http_threads);
  if (r.has("max_connections")) r.integer("max_connections", c.max_connections);
  if (r.has("log_level")) r.string("log_level", c.log_level);
  if (r.has("token_file")) r.string("token_file", c.token_file);
  if (r.has("checkpoint_interval")) r.number("checkpoint_interval", c.checkpoint_interval, "s");
  if (r.has("public_reads")) r.boolean("public_reads", c.public_reads);
  if (j.is_object() && j.contains("limits")) apply_limits_json(c.limits, j["limits"], errors);
  if (r.has("executor")) r.string("executor", c.executor);
  if (j.is_object() && j.contains("slurm")) apply_slurm_json(c.slurm, j["slurm"], errors);
  if (r.has("body_limit")) {
    int bytes = 0;
    r.integer("body_limit", bytes);
    c.body_limit = std::size_t(std::max(0, bytes));
  }
  static const char* known[] = {"bind",
                                "port",
                                "database",
                                "workers",
                                "http_threads",
                                "log_level",
                                "body_limit",
                                "token_file",
                                "public_reads",
                                "limits",
                                "checkpoint_interval",
                                "max_connections",
                                "executor",
                                "slurm"};
  if (j.is_object())
    for (const auto& [key, value] : j.items())
      if (std::find(std::begin(known), std::end(known), key) == std::end(known) &&
          !is_config_comment(key))
        errors.push_back({key, value.dump(),
                          "no such setting (known: bind, port, database, workers, http_threads, "
                          "log_level, body_limit, token_file, public_reads, limits, "
                          "max_connections, checkpoint_interval, executor, slurm)"});
  for (auto& e : errors) e.allowed += " (in " + source + ")";
  if (!errors.empty()) throw InvalidInput(errors);
}

void apply_environment(DaemonConfig& c, const std::function<const char*(const char*)>& env) {
  std::vector<FieldError> errors;
  const auto integer = [&](const char* name, int& out) {
    const char* v = env(name);
    if (!v) return;
    char* end = nullptr;
    const long n = std::strtol(v, &end, 10);
    if (*v == '\0' || *end != '\0' || n < -1000000 || n > 1000000)
      errors.push_back(
          {name, std::string("\"") + v + "\"", "an integer (see the setting's range)"});
    else
      out = int(n);
  };
  if (const char* v = env("GRANLAB_BIND")) c.bind = v;
  if (const char* v = env("GRANLAB_DATABASE")) c.database = v;
  if (const char* v = env("GRANLAB_TOKEN_FILE")) c.token_file = v;
  if (const char* v = env("GRANLAB_EXECUTOR")) c.executor = v;
  integer("GRANLAB_PORT", c.port);
  integer("GRANLAB_WORKERS", c.workers);
  integer("GRANLAB_HTTP_THREADS", c.http_threads);
  if (const char* v = env("GRANLAB_PUBLIC_READS")) {
    const std::string s = v;
    if (s == "1" || s == "true")
      c.public_reads = true;
    else if (s == "0" || s == "false")
      c.public_reads = false;
    else
      errors.push_back({"GRANLAB_PUBLIC_READS", "\"" + s + "\"", "1, true, 0 or false"});
  }
  if (const char* v = env("GRANLAB_CHECKPOINT_INTERVAL")) {
    char* end = nullptr;
    const double s = std::strtod(v, &end);
    if (*v == '\0' || *end != '\0')
      errors.push_back(
          {"GRANLAB_CHECKPOINT_INTERVAL", std::string("\"") + v + "\"", "a number of seconds"});
    else
      c.checkpoint_interval = s;
  }
  if (!errors.empty()) throw InvalidInput(errors);
}

bool is_loopback_address(const std::string& bind) {
  if (bind == "localhost") return true;
  in_addr v4{};
  if (::inet_pton(AF_INET, bind.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  return ::inet_pton(AF_INET6, bind.c_str(), &v6) == 1 && IN6_IS_ADDR_LOOPBACK(&v6);
}

void check_config(const DaemonConfig& c) {
  std::vector<FieldError> errors;
  if (!is_loopback_address(c.bind) && c.token_file.empty())
    errors.push_back({"bind", "\"" + c.bind + "\"",
                      "a loopback address (127.0.0.1, ::1) unless token_file is set: a server "
                      "other machines can reach serves only clients that hold its token"});
  if (c.public_reads && c.token_file.empty())
    errors.push_back(
        {"public_reads", "true", "only with token_file (without a token every request is served)"});
  if (c.port < 0 || c.port > 65535)
    errors.push_back({"port", std::to_string(c.port), "0 (any free port) to 65535"});
  if (c.workers < 0 || c.workers > 256)
    errors.push_back({"workers", std::to_string(c.workers), "0 (one per core) to 256"});
  if (c.http_threads < 1 || c.http_threads > 64)
    errors.push_back({"http_threads", std::to_string(c.http_threads), "1 to 64"});
  if (c.max_connections < 1 || c.max_connections > 100000)
    errors.push_back({"max_connections", std::to_string(c.max_connections), "1 to 100000"});
  if (c.database.empty()) errors.push_back({"database", "\"\"", "a file path"});
  if (!(c.checkpoint_interval == 0 ||
        (c.checkpoint_interval >= 0.1 && c.checkpoint_interval <= 86400)))
    errors.push_back({"checkpoint_interval", nlohmann::json(c.checkpoint_interval).dump(),
                      "0 (no checkpoints) or 0.1 to 86400 seconds"});
  if (c.executor != "local" && c.executor != "slurm")
    errors.push_back({"executor", "\"" + c.executor + "\"",
                      "local (this machine's worker threads) or slurm (sbatch to a cluster)"});
  if (c.executor == "slurm") check_slurm_options(c.slurm, errors);
  if (c.body_limit < 1024)
    errors.push_back({"body_limit", std::to_string(c.body_limit), "at least 1024 bytes"});
  static const char* levels[] = {"trace", "debug", "info", "warn", "error"};
  if (std::find(std::begin(levels), std::end(levels), c.log_level) == std::end(levels))
    errors.push_back({"log_level", "\"" + c.log_level + "\"", "trace, debug, info, warn or error"});
  if (!errors.empty()) throw InvalidInput(errors);
}

}  // namespace granlab::daemon
