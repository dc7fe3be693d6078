#include "store/slurm_run_store.hpp"

namespace granlab::daemon {

void SlurmRunStore::put(const SlurmRunRow& r) {
  db_.write([&](Connection& c) {
    c.execute(
        "INSERT OR REPLACE INTO slurm_runs (run_id, uuid, slurm_job_id, attempt, submitted, "
        "spool) VALUES (?, ?, ?, ?, ?, ?)",
        r.run_id, r.uuid, r.slurm_job_id, r.attempt, r.submitted, r.spool);
  });
}

void SlurmRunStore::set_job_id(std::int64_t run_id, std::int64_t slurm_job_id) {
  db_.write([&](Connection& c) {
    c.execute("UPDATE slurm_runs SET slurm_job_id = ? WHERE run_id = ?", slurm_job_id, run_id);
  });
}

void SlurmRunStore::drop(std::int64_t run_id) {
  db_.write([&](Connection& c) { c.execute("DELETE FROM slurm_runs WHERE run_id = ?", run_id); });
}

std::vector<SlurmRunRow> SlurmRunStore::all() {
  return db_.read([&](Connection& c) {
    auto& q = c.prepared(
        "SELECT s.run_id, r.job_id, s.uuid, s.slurm_job_id, s.attempt, s.submitted, s.spool "
        "FROM slurm_runs s JOIN runs r ON r.id = s.run_id ORDER BY s.run_id");
    std::vector<SlurmRunRow> out;
    while (q.executeStep())
      out.push_back({q.getColumn(0).getInt64(), q.getColumn(1).getInt64(),
                     q.getColumn(2).getString(), q.getColumn(3).getInt64(), q.getColumn(4).getInt(),
                     q.getColumn(5).getString(), q.getColumn(6).getString()});
    q.reset();
    return out;
  });
}

}  // namespace granlab::daemon
