// One row of `jobs` or `runs` <-> the record types: the column lists and their readers, shared
// by the store's writes (job_store.cpp) and reads (job_store_queries.cpp).
#pragma once

#include <string>

#include <SQLiteCpp/Statement.h>

#include "store/job_types.hpp"

namespace granlab::daemon::rows {

inline const char* const kJobColumns = "id, kind, state, request, error, created, updated, owner";
inline const char* const kRunColumns =
    "id, job_id, amplitude, frequency, purpose, state, error, scene, scene_hash, "
    "engine_version, cached_from, e_kin, e_kin_sigma, e_kin_count, t_gran, t_gran_sigma, "
    "t_gran_count, steps, planned_steps, cpu_seconds, wall_seconds, summary, created, started, "
    "finished, "
    // started and finished as milliseconds since the epoch, stored when they were (NULL while
    // empty): no time is parsed on read.
    "started_ms, finished_ms, chained, resolution, samples_pruned";

// A state as an SQL literal ('queued') and the ended or open states as an SQL list, spelled by
// the state's name table (the names hold no quote to escape).
inline std::string sql(JobState s) {
  return std::string("'") + to_string(s) + "'";
}
inline std::string sql_states(bool terminal) {
  std::string out;
  for (const auto& [state, name] : EnumNames<JobState>::table)
    if (is_terminal(state) == terminal) out += (out.empty() ? "(" : ", ") + sql(state);
  return out + ")";
}
inline const std::string& sql_ended() {
  static const std::string s = sql_states(true);
  return s;
}
inline const std::string& sql_open() {
  static const std::string s = sql_states(false);
  return s;
}

JobRecord read_job(SQLite::Statement& q);  // columns in kJobColumns order
RunRecord read_run(SQLite::Statement& q);  // columns in kRunColumns order
// An Estimate as three columns (value, sigma, count) from `col`; NULL when not measured.
void bind_estimate(SQLite::Statement& q, int col, const Estimate& e);

}  // namespace granlab::daemon::rows
