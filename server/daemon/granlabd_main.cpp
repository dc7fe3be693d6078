// granlabd: the lab's simulation server. Takes jobs over JSON/HTTP, runs them on a pool of
// engine threads, keeps everything in one SQLite file. SIGTERM/SIGINT: stop accepting, stop
// the running engines at their next check, requeue their runs, exit 0.
// --restore FILE starts from a backup (granlab server backup). Exit status: 0 clean stop, 1
// could not start (or restore), 2 bad configuration.
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "daemon_config.hpp"
#include "engine/simd_path.hpp"
#include "http/api_handler.hpp"
#include "http/http_server.hpp"
#include "http/token_file.hpp"
#include "jobs/job_service.hpp"
#include "scene/field_error.hpp"
#include "scene/json_bounded_parse.hpp"
#include "store/database.hpp"
#include "store/database_backup.hpp"

using namespace granlab;
using namespace granlab::daemon;

namespace {

// --add-token NAME ROLE: a new line in the token file (docs/security.md), the token printed
// once on stdout (the file keeps its hash only). The running daemon reads the file again.
int append_token(const std::string& path, const std::string& name, const std::string& role) {
  if (path.empty()) {
    std::cerr << "granlabd: --add-token needs --token-file (or token_file in --config)\n";
    return 2;
  }
  const auto r = enum_from_name<Role>(role);
  if (!r) {
    std::cerr << "granlabd: --add-token: the role \"" << role << "\" is not "
              << enum_choices<Role>() << "\n";
    return 2;
  }
  try {
    std::vector<NamedToken> have;
    if (std::filesystem::exists(path)) have = parse_token_list(read_private_file(path), path);
    for (const NamedToken& t : have)
      if (t.name == name) {
        std::cerr << "granlabd: " << path << " has a token named " << name
                  << " already; remove its line to revoke it first\n";
        return 2;
      }
    const auto [line, new_token] = new_token_line(name, *r);
    const bool fresh = !std::filesystem::exists(path);
    {
      std::ofstream out(path, std::ios::app);
      if (!out) throw std::runtime_error("cannot write " + path);
      if (fresh)
        out << "# NAME ROLE sha256:HEX (granlabd --add-token); roles: read, submit, admin\n";
      out << line << "\n";
    }
    std::filesystem::permissions(
        path, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
    std::cout << new_token << "\n";
    std::cerr << "granlabd: added " << name << " (" << role << ") to " << path
              << "; the token above is shown once\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "granlabd: --add-token: " << e.what() << "\n";
    return 2;
  }
}

int refuse_config(const InvalidInput& e) {
  std::cerr << "granlabd: configuration refused:\n";
  for (const auto& fe : e.errors()) std::cerr << "  " << fe.message() << "\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"granlabd: the granlab simulation server (JSON/HTTP API, see docs/api.md)"};
  std::string config_path, restore_from;
  std::vector<std::string> add_token;
  DaemonConfig flags;
  app.add_option("--add-token", add_token,
                 "NAME ROLE (read, submit or admin): append a new named token to --token-file "
                 "(created mode 600 if missing), print the token once, and exit")
      ->expected(2);
  app.add_option("--restore", restore_from,
                 "start from this backup (granlab server backup): copied to --database, which "
                 "must not exist yet; running runs continue from their checkpoints");
  app.add_option("--config", config_path, "JSON file with bind, port, database, workers, ...");
  app.add_option("--bind", flags.bind, "address to listen on (default 127.0.0.1)");
  app.add_option("--port", flags.port, "TCP port, 0 for any free one (default 8765)");
  app.add_option("--database", flags.database, "SQLite file (default ./var/granlab.db)");
  app.add_option("--workers", flags.workers, "engine threads, 0 = one per core (default)");
  app.add_option("--http-threads", flags.http_threads,
                 "HTTP I/O threads, and as many for the API handler (default 2)");
  app.add_option("--max-connections", flags.max_connections,
                 "connections served at once; more are answered 429 (default 512)");
  app.add_option("--port-file", flags.port_file, "write the bound port to this file");
  app.add_option("--log-level", flags.log_level, "trace, debug, info, warn, error");
  app.add_option("--checkpoint-interval", flags.checkpoint_interval,
                 "seconds between checkpoints of a running run, 0 = none (default 60)");
  app.add_option("--token-file", flags.token_file,
                 "require the token in this file from every client (Authorization: Bearer); "
                 "the file must be readable by its owner only");
  app.add_flag("--public-reads", flags.public_reads,
               "with --token-file: serve GET requests without the token");
  app.add_option("--executor", flags.executor,
                 "where runs execute: local (worker threads, default) or slurm (sbatch)");
  app.add_option("--slurm-partition", flags.slurm.partition,
                 "with --executor slurm: sbatch --partition");
  app.add_option("--slurm-account", flags.slurm.account, "with --executor slurm: sbatch --account");
  app.add_option("--slurm-time-limit", flags.slurm.time_limit,
                 "with --executor slurm: sbatch --time per job (a job stopped by it continues "
                 "from its checkpoint in a new job)");
  app.add_option("--slurm-spool-dir", flags.slurm.spool_dir,
                 "with --executor slurm: the runs' spool, on storage every node sees at the "
                 "same path (default ./var/spool)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  DaemonConfig config;
  std::string token;  // none: the access list holds the tokens
  std::optional<AccessList> access;
  try {
    if (!config_path.empty()) {
      std::ifstream in(config_path);
      if (!in) {
        std::cerr << "granlabd: cannot read --config " << config_path << "\n";
        return 2;
      }
      nlohmann::json j;
      try {
        j = parse_json_bounded(std::string(std::istreambuf_iterator<char>(in), {}));
      } catch (const JsonTooDeep& e) {
        throw InvalidInput({{config_path, e.found(), JsonTooDeep::allowed()}});
      } catch (const nlohmann::json::exception& e) {
        std::cerr << "granlabd: --config " << config_path << " is not JSON: " << e.what() << "\n";
        return 2;
      }
      apply_config_json(config, j, config_path);
    }
    apply_environment(config, [](const char* n) { return std::getenv(n); });
    if (app.count("--bind")) config.bind = flags.bind;
    if (app.count("--port")) config.port = flags.port;
    if (app.count("--database")) config.database = flags.database;
    if (app.count("--workers")) config.workers = flags.workers;
    if (app.count("--http-threads")) config.http_threads = flags.http_threads;
    if (app.count("--port-file")) config.port_file = flags.port_file;
    if (app.count("--max-connections")) config.max_connections = flags.max_connections;
    if (app.count("--log-level")) config.log_level = flags.log_level;
    if (app.count("--token-file")) config.token_file = flags.token_file;
    if (app.count("--public-reads")) config.public_reads = flags.public_reads;
    if (app.count("--checkpoint-interval")) config.checkpoint_interval = flags.checkpoint_interval;
    if (app.count("--executor")) config.executor = flags.executor;
    if (app.count("--slurm-partition")) config.slurm.partition = flags.slurm.partition;
    if (app.count("--slurm-account")) config.slurm.account = flags.slurm.account;
    if (app.count("--slurm-time-limit")) config.slurm.time_limit = flags.slurm.time_limit;
    if (app.count("--slurm-spool-dir")) config.slurm.spool_dir = flags.slurm.spool_dir;
    if (config.slurm.worker_program.empty())  // granlab-sim is installed beside granlabd
      config.slurm.worker_program =
          (std::filesystem::read_symlink("/proc/self/exe").parent_path() / "granlab-sim").string();
    if (!add_token.empty()) return append_token(config.token_file, add_token[0], add_token[1]);
    check_config(config);
    if (!config.token_file.empty()) access = AccessList::from_file(config.token_file);
  } catch (const InvalidInput& e) {
    return refuse_config(e);
  } catch (const std::runtime_error& e) {  // the token file's reason
    std::cerr << "granlabd: configuration refused:\n  " << e.what() << "\n";
    return 2;
  }

  auto logger = spdlog::stderr_logger_mt("granlabd");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %l %v");
  spdlog::set_level(spdlog::level::from_str(config.log_level));

  // Block the stop signals in every thread; the main thread waits for them with sigwait.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  if (!restore_from.empty()) {
    try {
      restore_database(restore_from, config.database);
      spdlog::info("restored {} from the backup {}", config.database, restore_from);
    } catch (const std::exception& e) {
      std::cerr << "granlabd: " << e.what() << "\n";
      return 1;
    }
  }
  try {
    Database db(config.database);
    JobStore jobs(db);
    SeriesStore series(db);
    JobService service(jobs, series, config.executor_factory(), config.limits);
    service.set_checkpoint_interval(config.checkpoint_interval);
    ApiHandler api(service, jobs, series, db,
                   {GRANLAB_VERSION, config.database, token, config.public_reads, access});
    std::string kernels;  // a GRANLAB_SIMD this CPU cannot run stops the start, not a run
    try {
      kernels = simd_path_report();
    } catch (const std::exception& e) {
      std::cerr << "granlabd: " << e.what() << "\n";
      return 2;
    }
    HttpServerOptions http;
    http.bind = config.bind;
    http.port = std::uint16_t(config.port);
    http.threads = config.http_threads;
    http.handler_threads = config.http_threads;  // as many for the handler (SQLite, planning)
    http.body_limit = config.body_limit;
    http.max_connections = config.max_connections;
    HttpServer server(http, [&api](const HttpRequest& r) { return api.handle(r); });
    service.start();
    server.start();
    spdlog::info("granlabd {} listening on {}:{}, database {}, {}", GRANLAB_VERSION, config.bind,
                 server.port(), config.database, service.executor_description());
    spdlog::info("engine kernels: {}", kernels);
    spdlog::info("access: {}", !access               ? "no token (loopback only)"
                               : config.public_reads ? "token for submissions and cancellations"
                                                     : "token for every request");
    if (config.executor == "slurm")
      spdlog::info(
          "Slurm jobs checkpoint into their spool every {} s of wall time, and when "
          "Slurm stops them (stored in the database as they come)",
          config.slurm.checkpoint_seconds);
    else if (config.checkpoint_interval > 0)
      spdlog::info("running runs are checkpointed every {} s of wall time",
                   config.checkpoint_interval);
    else
      spdlog::info("checkpoints are off: an interrupted run starts again from its first step");
    if (!config.port_file.empty()) std::ofstream(config.port_file) << server.port() << "\n";

    int sig = 0;
    sigwait(&stop_signals, &sig);
    spdlog::info("signal {}: stopping", sig == SIGTERM ? "SIGTERM" : "SIGINT");
    server.stop();
    service.shutdown();
    spdlog::info("stopped cleanly");
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("cannot start: {}", e.what());
    return 1;
  }
}
