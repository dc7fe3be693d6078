#include "store/sample_pruning.hpp"

#include <algorithm>
#include <chrono>
#include <vector>

#include "store/job_rows.hpp"
#include "store/series_store.hpp"
#include "store/utc_time.hpp"

namespace granlab::daemon {

namespace {

using Clock = std::chrono::steady_clock;

std::int64_t database_bytes(Database& db) {
  return db.read([](Connection& c) {
    return c.db().execAndGet("PRAGMA page_count").getInt64() *
           c.db().execAndGet("PRAGMA page_size").getInt64();
  });
}

}  // namespace

PruneReport prune_samples(Database& db, const PruneOptions& o) {
  const auto t0 = Clock::now();
  PruneReport rep;
  rep.bytes_before = database_bytes(db);
  // One write transaction, timed: the longest is how long others waited for the writer.
  const auto step = [&](auto&& fn) {
    const auto s0 = Clock::now();
    auto out = db.write(fn);
    rep.longest_step_seconds = std::max(rep.longest_step_seconds,
                                        std::chrono::duration<double>(Clock::now() - s0).count());
    ++rep.steps;
    return out;
  };
  const std::vector<std::int64_t> runs = db.read([&](Connection& c) {
    auto& q = c.prepared("SELECT id FROM runs WHERE state IN " + rows::sql_ended() +
                         " AND finished_ms < ? AND samples_pruned = '' ORDER BY id");
    q.bind(1, o.finished_before_ms);
    std::vector<std::int64_t> ids;
    while (q.executeStep()) ids.push_back(q.getColumn(0).getInt64());
    return ids;
  });
  for (const std::int64_t run : runs) {
    const std::int64_t end = sample_id(run, kMaxSamplesPerRun - 1) + 1;
    for (std::int64_t from = sample_id(run, 0); from < end;) {
      // The next rows_per_step samples of the run, by their ids (a run's are contiguous).
      const std::int64_t last = db.read([&](Connection& c) {
        auto& q = c.prepared(
            "SELECT id FROM samples WHERE id >= ? AND id < ? ORDER BY id "
            "LIMIT 1 OFFSET ?");
        q.bind(1, from);
        q.bind(2, end);
        q.bind(3, o.rows_per_step - 1);
        return q.executeStep() ? q.getColumn(0).getInt64() + 1 : end;
      });
      rep.samples += step([&](Connection& c) {
        return std::int64_t(c.execute("DELETE FROM samples WHERE id >= ? AND id < ?", from, last));
      });
      from = last;
    }
    step([&](Connection& c) {
      return c.execute("UPDATE runs SET samples_pruned = ? WHERE id = ?", utc_now(), run);
    });
    ++rep.runs;
  }
  // The freed pages back to the file system, a few at a time (while that frees any: a file
  // without incremental auto-vacuum keeps them for its next samples).
  const auto free_pages = [&] {
    return db.read(
        [](Connection& c) { return c.db().execAndGet("PRAGMA freelist_count").getInt64(); });
  };
  for (std::int64_t left = free_pages(), before = left + 1; left > 0 && left < before;
       before = left, left = free_pages())
    step([&](Connection& c) {
      c.db().exec("PRAGMA incremental_vacuum(" + std::to_string(o.pages_per_step) + ")");
      return 0;
    });
  rep.bytes_after = database_bytes(db);
  rep.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return rep;
}

}  // namespace granlab::daemon
