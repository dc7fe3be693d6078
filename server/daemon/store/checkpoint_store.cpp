#include "store/checkpoint_store.hpp"

#include "store/job_types.hpp"

namespace granlab::daemon {

void CheckpointStore::write(Connection& c, std::int64_t run_id, const DriveCheckpoint& checkpoint) {
  const std::string bytes = encode_checkpoint(checkpoint);
  c.execute(
      "INSERT OR REPLACE INTO run_checkpoints (run_id, engine_version, step, samples, state, "
      "created) VALUES (?, ?, ?, ?, ?, ?)",
      run_id, checkpoint.engine_version, checkpoint.sim.step, checkpoint.samples, Blob{bytes},
      utc_now());
}

std::optional<StoredCheckpoint> CheckpointStore::find(std::int64_t run_id) {
  return db_.read([&](Connection& c) -> std::optional<StoredCheckpoint> {
    auto& q = c.prepared(
        "SELECT engine_version, step, samples, state, created FROM run_checkpoints "
        "WHERE run_id = ?");
    q.bind(1, run_id);
    if (!q.executeStep()) return std::nullopt;
    StoredCheckpoint s;
    s.run_id = run_id;
    s.engine_version = q.getColumn(0).getInt();
    s.step = q.getColumn(1).getInt64();
    s.samples = q.getColumn(2).getInt64();
    const auto state = q.getColumn(3);
    s.bytes.assign(static_cast<const char*>(state.getBlob()), std::size_t(state.getBytes()));
    s.created = q.getColumn(4).getString();
    q.reset();
    return s;
  });
}

void CheckpointStore::drop(Connection& c, std::int64_t run_id) {
  c.execute("DELETE FROM run_checkpoints WHERE run_id = ?", run_id);
}

void CheckpointStore::drop(std::int64_t run_id) {
  db_.write([&](Connection& c) { drop(c, run_id); });
}

}  // namespace granlab::daemon
