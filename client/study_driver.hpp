// Runs a study plan through granlabd: submits each item's job once (recorded in a state file,
// so a second call follows the same jobs instead of submitting new ones), plans the items
// that wait for another's result when it arrives, and follows them all with one progress
// line: jobs done, runs, steps and an ETA from the throughput it measures.
#pragma once

#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "api/job_result.hpp"
#include "api/run_reply.hpp"
#include "daemon_client.hpp"
#include "job_follow.hpp"
#include "study_plan.hpp"

namespace granlab::client {

struct StudyJob {
  long long id = 0;
  nlohmann::json request;   // as submitted
  std::string state;        // the job's last known state
  nlohmann::json progress;  // its last known progress (null before the first look)
  // GET /v1/jobs/{id}/result and /runs once it ended (none before; a job that ended without a
  // result has none after); the slow chains' runs with their per-cycle means.
  std::optional<api::JobResult> result;
  std::vector<api::RunReply> runs;
  bool ended_read = false;
  std::string note;         // why an item has no job (its prerequisite gave no f_c)
};

struct StudyStatus {
  std::map<std::string, StudyJob> jobs;  // by item key
  int ended = 0, items = 0;
  bool finished() const { return ended == items; }
};

class StudyDriver {
 public:
  // `state_path`: the JSON file that remembers the jobs (its directory is created).
  StudyDriver(DaemonClient& client, StudyPlan plan, std::string state_path);
  // Submits what can be submitted, then with `wait` follows until every item has ended (or
  // `timeout_seconds` passed, 0 = none); returns the status.
  StudyStatus run(bool wait, FollowDisplay display, double timeout_seconds = 0);
  const StudyPlan& plan() const { return plan_; }

 private:
  void load_state();
  void save_state() const;
  void submit_ready();
  void refresh();
  void show(FollowDisplay display, double rate);

  DaemonClient& client_;
  StudyPlan plan_;
  std::string state_path_;
  StudyStatus status_;
};

// The study's state file by default: var/studies/<name>-<accuracy>.json under the directory
// it is run in (as the quickstart's database is).
std::string default_study_state(const StudyPlan& plan);

}  // namespace granlab::client
