// granlabd's settings. Precedence, lowest first: built-in defaults (work on a laptop), the
// JSON file of --config, the environment (GRANLAB_BIND, GRANLAB_PORT, GRANLAB_DATABASE,
// GRANLAB_WORKERS, GRANLAB_HTTP_THREADS, GRANLAB_TOKEN_FILE, GRANLAB_CHECKPOINT_INTERVAL,
// GRANLAB_PUBLIC_READS, GRANLAB_EXECUTOR), then
// command-line flags.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "executor/run_executor.hpp"
#include "jobs/job_limits.hpp"
#include "slurm/slurm_options.hpp"

namespace granlab::daemon {

struct DaemonConfig {
  std::string bind = "127.0.0.1";
  int port = 8765;
  std::string database = "./var/granlab.db";
  int workers = 0;  // 0: one per core
  int http_threads = 2;
  std::size_t body_limit = 1 << 20;
  int max_connections = 512;  // HttpServerOptions::max_connections
  std::string port_file;  // write the bound port here once listening (tests, scripts)
  std::string log_level = "info";
  std::string token_file;  // when set, clients must send its token (see ApiInfo::token)
  // With a token: GETs are served without it (submissions and cancellations still need it).
  bool public_reads = false;
  JobLimits limits;  // the config's "limits" object
  // Seconds of wall time between two checkpoints of a running run (0: none): a crash loses at
  // most this much of each run's work.
  double checkpoint_interval = 60;
  // Where runs execute: "local" (the worker threads) or "slurm" (the options below).
  std::string executor = "local";
  SlurmOptions slurm;

  int resolved_workers() const;
  // Where the job service's runs execute: `executor` local (the pool) or slurm.
  ExecutorFactory executor_factory() const;
};

// Applies a config file's JSON object; throws InvalidInput naming unknown or bad fields.
void apply_config_json(DaemonConfig& c, const nlohmann::json& j, const std::string& source);
// Applies GRANLAB_* variables read through getenv (injectable for tests).
void apply_environment(DaemonConfig& c, const std::function<const char*(const char*)>& getenv_fn);
// Throws InvalidInput; among the rules, an address other machines can reach needs a token.
void check_config(const DaemonConfig& c);
bool is_loopback_address(const std::string& bind);  // 127.0.0.0/8, ::1, localhost

}  // namespace granlab::daemon
