// The daemon's records: jobs, their runs and the events of their life, as plain values.
// Jobs and runs share one small closed set of states; why a job failed is kept apart
// (`error`), never folded into the state.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "engine/cycle_averages.hpp"
#include "engine/initial_packing.hpp"
#include "scene/enum_names.hpp"
#include "store/utc_time.hpp"

namespace granlab::daemon {

enum class JobKind { run, sweep, fc_search };
enum class JobState { queued, running, succeeded, failed, cancelled };
using RunState = JobState;
// Why a run exists inside its job: a sweep point, an f_c-search point, or a point added
// above f_c for the exponent fit.
enum class RunPurpose { point, search, exponent };

}  // namespace granlab::daemon

// The names in the API, the database and the log: the only place each enum is spelled
// (scene/enum_names.hpp).
namespace granlab {
template <>
struct EnumNames<daemon::JobKind> {
  static constexpr std::array table{std::pair{daemon::JobKind::run, "run"},
                                    std::pair{daemon::JobKind::sweep, "sweep"},
                                    std::pair{daemon::JobKind::fc_search, "fc_search"}};
};
template <>
struct EnumNames<daemon::JobState> {
  static constexpr std::array table{std::pair{daemon::JobState::queued, "queued"},
                                    std::pair{daemon::JobState::running, "running"},
                                    std::pair{daemon::JobState::succeeded, "succeeded"},
                                    std::pair{daemon::JobState::failed, "failed"},
                                    std::pair{daemon::JobState::cancelled, "cancelled"}};
};
template <>
struct EnumNames<daemon::RunPurpose> {
  static constexpr std::array table{std::pair{daemon::RunPurpose::point, "point"},
                                    std::pair{daemon::RunPurpose::search, "search"},
                                    std::pair{daemon::RunPurpose::exponent, "exponent"}};
};
}  // namespace granlab

namespace granlab::daemon {

// Spelled out so that lookup from inside granlab::daemon finds them beside its other overloads.
inline const char* to_string(JobKind k) {
  return granlab::to_string(k);
}
inline const char* to_string(JobState s) {
  return granlab::to_string(s);
}
inline const char* to_string(RunPurpose p) {
  return granlab::to_string(p);
}
bool is_terminal(JobState);

struct JobRecord {
  std::int64_t id = 0;
  JobKind kind = JobKind::run;
  JobState state = JobState::queued;
  // The accepted body, its scene in canonical form, as stored JSON text: parsed only by the
  // planner, copied verbatim into API responses.
  std::string request;
  std::string error;             // why it failed ("" unless failed)
  std::string created, updated;  // ISO 8601 UTC
  std::string owner;             // who submitted it (a token's name; "" without tokens)
};

// A run to be created: one engine execution of one canonical scene.
struct NewRun {
  double amplitude = 0, frequency = 0;
  RunPurpose purpose = RunPurpose::point;
  std::string scene;  // canonical JSON text
  std::string scene_hash;
  double planned_steps = 0;
  bool chained = false;  // starts from the end state of the job's previous run at its amplitude
  std::string resolution = "{}";  // resolution_json() of its ResolvedScene (resolved_scene.hpp)
};

struct RunRecord {
  std::int64_t id = 0, job_id = 0;
  double amplitude = 0, frequency = 0;
  RunPurpose purpose = RunPurpose::point;
  RunState state = RunState::queued;
  std::string error;
  std::string scene, scene_hash;
  int engine_version = 0;
  std::optional<std::int64_t> cached_from;  // the run whose stored result this one reuses
  bool chained = false;                     // of a chained sweep (NewRun::chained)
  std::string resolution = "{}";            // NewRun::resolution
  std::string samples_pruned;  // when its samples were pruned (UTC); empty: they are kept
  Estimate e_kin, t_gran;                   // valid when succeeded
  std::int64_t steps = 0;
  double planned_steps = 0;
  double cpu_seconds = 0, wall_seconds = 0;
  nlohmann::json summary;  // the engine's RunResult as JSON (null until finished)
  std::string created, started, finished;
  // started and finished as seconds since the epoch, stored with the texts (store/utc_time.hpp;
  // NaN while empty): the cost's wall time is their difference.
  double started_seconds = std::numeric_limits<double>::quiet_NaN();
  double finished_seconds = std::numeric_limits<double>::quiet_NaN();
};

struct JobEvent {
  std::int64_t id = 0, job_id = 0;
  std::string time;
  JobState state = JobState::queued;
  std::string message;
};

// What a finished engine execution left behind, written with the run's final state.
struct RunOutcome {
  RunState state = RunState::succeeded;
  std::string error;
  Estimate e_kin, t_gran;
  std::int64_t steps = 0;
  double cpu_seconds = 0, wall_seconds = 0;
  nlohmann::json summary;
  std::vector<CycleMean> cycles;
  std::vector<GrainInit> final_state;  // a chained run's end state, stored with its end
};

nlohmann::json to_json(const RunRecord& r);   // the API's run body
nlohmann::json run_cost(const RunRecord& r);  // steps, grain-steps, CPU, wall, shortcuts
nlohmann::json to_json(const JobEvent& e);

}  // namespace granlab::daemon
