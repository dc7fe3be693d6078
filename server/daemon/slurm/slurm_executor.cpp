#include "slurm/slurm_executor.hpp"

#include <ctime>
#include <fstream>
#include <random>

#include <spdlog/spdlog.h>

#include "slurm/command_runner.hpp"
#include "store/job_types.hpp"
#include "store/utc_time.hpp"

namespace granlab::daemon {

namespace {

std::string new_uuid() {
  std::random_device rd;  // /dev/urandom
  static constexpr char hex[] = "0123456789abcdef";
  std::string s;
  for (int k = 0; k < 32; ++k) s += hex[rd() & 15u];
  return s;
}

std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// Seconds since a stored UTC time ("2026-12-14T19:02:03.123Z"); 0 when unreadable.
double age_of(const std::string& utc) {
  const auto then = parse_utc_ms(utc);
  return then ? double(utc_instant_now().ms - *then) / 1e3 : 0.0;
}

// The checkpoint's modification time, none without one (file_clock's epoch is not 1970:
// its counts may be negative, so no count can stand for "absent").
std::optional<std::int64_t> write_stamp(const spool::fs::path& p) {
  std::error_code ec;
  const auto t = spool::fs::last_write_time(p, ec);
  if (ec) return std::nullopt;
  return std::int64_t(t.time_since_epoch().count());
}

std::string log_tail(const spool::RunSpool& sp) {
  const auto text = spool::read_file_if_present(sp.log());
  if (!text || text->empty()) return "";
  std::string t = trimmed(*text);
  if (t.size() > 300) {
    std::size_t from = t.size() - 300;
    while (from < t.size() && (static_cast<unsigned char>(t[from]) & 0xC0) == 0x80) ++from;
    t = "…" + t.substr(from);  // whole UTF-8 characters: an error text must stay valid JSON
  }
  return "; its log ends: " + t;
}

}  // namespace

SlurmExecutor::SlurmExecutor(SlurmOptions options, Database& database, SpoolRunHost& host)
    : options_(std::move(options)), store_(database), host_(host) {
  options_.spool_dir = spool::fs::absolute(options_.spool_dir).lexically_normal().string();
}

ExecutorFactory slurm_executor(SlurmOptions options) {
  return [options = std::move(options)](const ExecutorHosts& hosts) {
    return std::make_unique<SlurmExecutor>(options, hosts.database, hosts.spool);
  };
}

SlurmExecutor::~SlurmExecutor() {
  stop();
}

std::string SlurmExecutor::describe() const {
  return "Slurm executor: spool " + options_.spool_dir + ", worker " + options_.worker_program +
         (options_.partition.empty() ? "" : ", partition " + options_.partition) +
         (options_.time_limit.empty() ? "" : ", time limit " + options_.time_limit) +
         (has_sacct_ ? ", sacct answers"
                     : ", no sacct (no slurmdbd): ended jobs are read from squeue and the spool");
}

void SlurmExecutor::start() {
  spool::fs::create_directories(options_.spool_dir);
  const CommandResult probe = run_command({"sacct", "-X", "-n", "-S", "now-60", "-o", "JobID"});
  has_sacct_ = probe.exit_code == 0;
  for (const SlurmRunRow& row : store_.all()) {
    Tracked t;
    t.task = {row.run_id, row.job_id};
    t.row = row;
    // Its grace period counts from its submission, not from this start.
    t.submitted =
        Clock::now() - std::chrono::milliseconds(std::int64_t(age_of(row.submitted) * 1e3));
    tracked_[row.run_id] = t;
    spdlog::info("job={} run={}: following Slurm job {} ({}), attempt {}", row.job_id, row.run_id,
                 row.slurm_job_id, store_.job_name(row), row.attempt);
  }
  submitted_ = int(tracked_.size());
  thread_ = std::thread([this] { loop(); });
}

void SlurmExecutor::push(const RunTask& task) {
  {
    std::lock_guard lock(mutex_);
    waiting_.push_back(task);
  }
  wake_.notify_one();
}

void SlurmExecutor::cancel_job(std::int64_t job_id) {
  {
    std::lock_guard lock(mutex_);
    std::erase_if(waiting_, [&](const RunTask& t) { return t.job_id == job_id; });
    cancel_jobs_.insert(job_id);
  }
  wake_.notify_one();
}

void SlurmExecutor::stop() {
  {
    std::lock_guard lock(mutex_);  // not between the loop's test and its wait
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::size_t SlurmExecutor::queued() const {
  std::lock_guard lock(mutex_);
  return waiting_.size();
}

int SlurmExecutor::busy() const {
  return submitted_.load();
}

void SlurmExecutor::loop() {
  auto last_poll = Clock::now() - std::chrono::hours(1);
  while (!stopping_) {
    {
      std::unique_lock lock(mutex_);
      // Woken for a run only when it can be submitted: at the cap it waits for the poll.
      wake_.wait_for(lock, std::chrono::duration<double>(options_.poll_seconds), [&] {
        return stopping_.load() || !cancel_jobs_.empty() ||
               (!waiting_.empty() && int(tracked_.size()) < options_.parallel_runs);
      });
    }
    if (stopping_) break;
    try {
      cancel_requested();
      submit_waiting();
      if (Clock::now() - last_poll >= std::chrono::duration<double>(options_.poll_seconds)) {
        last_poll = Clock::now();
        poll();
      }
    } catch (const std::exception& e) {
      spdlog::error("Slurm executor: {} (tries again at the next poll)", e.what());
    }
    submitted_ = int(tracked_.size());
  }
}

void SlurmExecutor::submit_waiting() {
  // At most parallel_runs jobs at once: a sweep of thousands neither meets the cluster's
  // submit limits nor holds this thread in one burst of sbatch calls.
  while (int(tracked_.size()) < options_.parallel_runs) {
    RunTask task;
    {
      std::lock_guard lock(mutex_);
      if (waiting_.empty() || stopping_ || !cancel_jobs_.empty()) return;
      task = waiting_.front();
      waiting_.pop_front();
    }
    try {
      submit_new(task);
    } catch (const std::exception& e) {
      spdlog::error("job={} run={}: not submitted: {}", task.job_id, task.run_id, e.what());
      store_.drop(task.run_id);
      host_.run_ended(task, spool::RunSpool{}, std::string("not submitted to Slurm: ") + e.what());
    }
  }
}

void SlurmExecutor::submit_new(const RunTask& task) {
  Tracked t;
  t.task = task;
  t.row.run_id = task.run_id;
  t.row.job_id = task.job_id;
  t.row.attempt = 1;
  t.row.uuid = new_uuid();
  t.row.spool =
      options_.spool_dir + "/run-" + std::to_string(task.run_id) + "-" + t.row.uuid.substr(0, 8);
  const spool::RunSpool sp{t.row.spool};
  spool::fs::create_directories(sp.dir);
  if (!host_.prepare_run(task, sp)) {
    spool::fs::remove_all(sp.dir);
    return;
  }
  submit(std::move(t));
}

void SlurmExecutor::submit(Tracked t) {
  const spool::RunSpool sp{t.row.spool};
  t.row.submitted = utc_now();
  t.row.slurm_job_id = 0;
  t.submitted = Clock::now();
  t.checkpoint_stamp = write_stamp(sp.checkpoint());
  store_.put(t.row);  // before sbatch: a crash in between finds the job by its name
  std::vector<std::string> argv = {"sbatch",
                                   "--parsable",
                                   "--job-name=" + store_.job_name(t.row),
                                   "--output=" + sp.log().string(),
                                   "--open-mode=append",
                                   "--requeue",
                                   "--ntasks=1",
                                   "--cpus-per-task=1"};
  if (!options_.partition.empty()) argv.push_back("--partition=" + options_.partition);
  if (!options_.account.empty()) argv.push_back("--account=" + options_.account);
  if (!options_.time_limit.empty()) argv.push_back("--time=" + options_.time_limit);
  for (const auto& a : options_.sbatch_args) argv.push_back(a);
  argv.push_back("--wrap=exec " + shell_quoted(options_.worker_program) + " --spool " +
                 shell_quoted(sp.dir.string()) + " --checkpoint-seconds " +
                 std::to_string(options_.checkpoint_seconds));
  const CommandResult r = run_command(argv);
  const auto id = r.exit_code == 0 ? parse_sbatch_job_id(r.out) : std::nullopt;
  const bool unknown = r.timed_out || r.exit_code < 0 || stopping_ ||
                       r.err.find("timed out") != std::string::npos ||
                       r.err.find("Unable to contact") != std::string::npos;
  if (!id && unknown) {
    // Slurm may have taken it: the row stays, and the poll finds the job by its name, or
    // submits it again once neither squeue nor sacct has known it for grace_seconds.
    spdlog::warn("job={} run={}: sbatch's answer is unknown ({}); looking for {} by its name",
                 t.task.job_id, t.task.run_id, trimmed(r.err), store_.job_name(t.row));
    tracked_[t.row.run_id] = std::move(t);
    return;
  }
  if (!id) {
    store_.drop(t.row.run_id);
    host_.run_ended(t.task, sp,
                    "sbatch refused the job (exit " + std::to_string(r.exit_code) +
                        "): " + trimmed(r.err.empty() ? r.out : r.err));
    return;
  }
  t.row.slurm_job_id = *id;
  store_.set_job_id(t.row.run_id, *id);
  spdlog::info("job={} run={}: submitted as Slurm job {} ({}), attempt {}", t.task.job_id,
               t.task.run_id, *id, store_.job_name(t.row), t.row.attempt);
  tracked_[t.row.run_id] = std::move(t);
}

void SlurmExecutor::cancel_requested() {
  std::set<std::int64_t> jobs;
  {
    std::lock_guard lock(mutex_);
    jobs.swap(cancel_jobs_);
  }
  if (jobs.empty()) return;
  for (auto it = tracked_.begin(); it != tracked_.end();) {
    if (!jobs.count(it->second.task.job_id)) {
      ++it;
      continue;
    }
    const CommandResult r = run_command({"scancel", "--name=" + store_.job_name(it->second.row)});
    spdlog::info("job={} run={}: scancel of Slurm job {}: {}", it->second.task.job_id, it->first,
                 it->second.row.slurm_job_id, r.exit_code == 0 ? "done" : trimmed(r.err));
    if (r.exit_code != 0) {  // followed on: the poll scancels it again while it is active
      ++it;
      continue;
    }
    host_.run_forgotten(it->first, spool::RunSpool{it->second.row.spool});
    store_.drop(it->first);
    it = tracked_.erase(it);
  }
}

std::vector<SlurmJobLine> SlurmExecutor::query(const std::vector<std::string>& names,
                                               bool accounting, double since_seconds) {
  std::vector<SlurmJobLine> out;
  for (std::size_t k = 0; k < names.size(); k += 50) {  // a command line of bounded length
    std::string list;
    for (std::size_t i = k; i < std::min(names.size(), k + 50); ++i)
      list += (list.empty() ? "" : ",") + names[i];
    const CommandResult r =
        accounting ? run_command({"sacct", "-X", "-n", "-P", "--name=" + list, "-S",
                                  "now-" + std::to_string(std::int64_t(since_seconds) + 3600), "-o",
                                  "JobID,JobName,State,ExitCode,Reason"})
                   : run_command({"squeue", "--noheader", "--states=all", "--name=" + list, "-o",
                                  "%i|%j|%T|%r"});
    if (r.exit_code != 0)
      throw std::runtime_error(std::string(accounting ? "sacct" : "squeue") +
                               " failed: " + trimmed(r.err));
    auto lines = accounting ? parse_sacct(r.out) : parse_squeue(r.out);
    out.insert(out.end(), lines.begin(), lines.end());
  }
  return out;
}

void SlurmExecutor::poll() {
  if (tracked_.empty()) return;
  std::vector<std::string> names;
  for (const auto& [id, t] : tracked_) names.push_back(store_.job_name(t.row));
  const auto queue = query(names, false, 0);
  std::vector<std::string> missing;
  const auto now = Clock::now();
  const auto grace = std::chrono::duration<double>(options_.grace_seconds);
  double oldest = 0;  // sacct looks back to the oldest submission asked about, and an hour
  for (const auto& [id, t] : tracked_)
    if (!find_job(queue, store_.job_name(t.row), t.row.slurm_job_id) &&
        now - t.submitted >= grace) {
      missing.push_back(store_.job_name(t.row));
      oldest = std::max(oldest, std::chrono::duration<double>(now - t.submitted).count());
    }
  std::vector<SlurmJobLine> accounted;
  bool accounting_answered = true;
  if (has_sacct_ && !missing.empty()) {
    try {
      accounted = query(missing, true, oldest);
    } catch (const std::exception& e) {  // slurmdbd away: those jobs stay unknown this time
      spdlog::warn("Slurm executor: {}", e.what());
      accounting_answered = false;
    }
  }
  for (auto it = tracked_.begin(); it != tracked_.end();) {
    Tracked& t = it->second;
    const std::string name = store_.job_name(t.row);
    auto line = find_job(queue, name, t.row.slurm_job_id);
    if (!line && now - t.submitted < grace) {
      ++it;
      continue;  // just submitted: accounting lags
    }
    if (!line && !accounting_answered) {
      ++it;
      continue;
    }
    if (!line) line = find_job(accounted, name, t.row.slurm_job_id);
    if (line && t.row.slurm_job_id == 0) {  // sbatch's answer was lost with a previous process
      t.row.slurm_job_id = line->job_id;
      store_.set_job_id(t.row.run_id, line->job_id);
    }
    bool forget = false;
    settle(t, line, forget);
    if (forget) {
      store_.drop(it->first);
      it = tracked_.erase(it);
    } else {
      ++it;
    }
  }
}

void SlurmExecutor::settle(Tracked& t, const std::optional<SlurmJobLine>& line, bool& forget) {
  const spool::RunSpool sp{t.row.spool};
  const std::string job = "Slurm job " + std::to_string(t.row.slurm_job_id);
  if (!host_.run_still_running(t.row.run_id)) {  // cancelled, or ended by a previous process
    if (line && slurm_phase(line->state) == SlurmPhase::active &&
        run_command({"scancel", "--name=" + store_.job_name(t.row)}).exit_code != 0)
      return;  // followed on until scancel works
    host_.run_forgotten(t.row.run_id, sp);
    forget = true;
    return;
  }
  if (line && slurm_phase(line->state) == SlurmPhase::active) {
    host_.run_progress(t.row.run_id, sp);
    return;
  }
  forget = true;
  if (spool::fs::exists(sp.result())) {
    host_.run_ended(t.task, sp, "");  // completed, or the worker's own failure report
    return;
  }
  // Ended without a result (or a TIMEOUT without a new checkpoint) as far as this host sees:
  // on shared storage its cache may be behind the node's writes for a while. Looked at again
  // for grace_seconds before deciding.
  if (line && !t.end_seen) t.end_seen = Clock::now();
  if (t.end_seen &&
      Clock::now() - *t.end_seen < std::chrono::duration<double>(options_.grace_seconds)) {
    const bool stopped = slurm_phase(line ? line->state : "") == SlurmPhase::stopped;
    const auto stamp = write_stamp(sp.checkpoint());
    if (!(stopped && stamp && stamp != t.checkpoint_stamp)) {
      forget = false;
      return;
    }
  }
  if (!line) {
    if (t.row.slurm_job_id == 0) {  // never reached Slurm: submit it now, under a new name
      forget = false;
      t.row.uuid = new_uuid();
      submit(t);
      return;
    }
    host_.run_ended(t.task, sp,
                    job + " (" + store_.job_name(t.row) + ") is no longer in squeue" +
                        (has_sacct_ ? " or sacct" : " (and there is no sacct to ask)") +
                        ", and it left no result in " + sp.dir.string() + log_tail(sp));
    return;
  }
  const std::string said =
      line->state +
      (line->reason.empty() || line->reason == "None" ? "" : " (" + line->reason + ")");
  switch (slurm_phase(line->state)) {
    case SlurmPhase::stopped: {
      // A time limit needs progress to be worth another job; a preemption or a failed node
      // does not (it may have struck before the first checkpoint).
      const auto stamp = write_stamp(sp.checkpoint());
      const bool progressed =
          (stamp && stamp != t.checkpoint_stamp) || line->state.rfind("TIMEOUT", 0) != 0;
      if (progressed && t.row.attempt < options_.max_attempts) {
        spdlog::info("job={} run={}: {} ended {}; submitted again from its checkpoint",
                     t.task.job_id, t.task.run_id, job, said);
        forget = false;
        t.row.attempt += 1;
        t.row.uuid = new_uuid();
        t.end_seen.reset();
        submit(t);  // replaces the row: the run is never without one
        return;
      }
      host_.run_ended(t.task, sp,
                      job + " ended " + said +
                          (t.row.attempt >= options_.max_attempts
                               ? " after " + std::to_string(t.row.attempt) + " attempts"
                               : ", with no new checkpoint to continue from") +
                          log_tail(sp));
      return;
    }
    case SlurmPhase::cancelled:
      host_.run_ended(t.task, sp, job + " was cancelled in Slurm, not through granlab: " + said);
      return;
    case SlurmPhase::completed:
      host_.run_ended(t.task, sp,
                      job + " completed but left no result in " + sp.dir.string() + log_tail(sp));
      return;
    default:
      host_.run_ended(t.task, sp,
                      job + " ended " + said +
                          (line->exit_code.empty() ? "" : ", exit code " + line->exit_code) +
                          log_tail(sp));
      return;
  }
}

}  // namespace granlab::daemon
