#include "store/frame_store.hpp"

#include "snapshot/snapshot_codec.hpp"

namespace granlab::daemon {

void FrameStore::put(std::int64_t run_id, const SnapshotFrame& f) {
  const std::string bytes = snapshot::encode_frame(f);
  db_.write([&](Connection& c) {
    c.execute(
        "INSERT OR REPLACE INTO run_frames (run_id, step, time, cycle, phase, grains, frame) "
        "VALUES (?, ?, ?, ?, ?, ?, ?)",
        run_id, f.step, f.time, f.cycle, f.phase, std::int64_t(f.x.size()), Blob{bytes});
  });
}

void FrameStore::erase(std::int64_t run_id) {
  db_.write([&](Connection& c) { c.execute("DELETE FROM run_frames WHERE run_id = ?", run_id); });
}

std::vector<FrameInfo> FrameStore::list(std::int64_t run_id) {
  return db_.read([&](Connection& c) {
    auto& q = c.prepared(
        "SELECT step, time, cycle, phase, grains FROM run_frames WHERE run_id = ? ORDER BY step");
    q.bind(1, run_id);
    std::vector<FrameInfo> out;
    while (q.executeStep())
      out.push_back({std::int64_t(out.size()), q.getColumn(0).getInt64(),
                     q.getColumn(1).getDouble(), q.getColumn(3).getDouble(),
                     q.getColumn(2).getInt(), q.getColumn(4).getInt()});
    q.reset();
    return out;
  });
}

std::optional<SnapshotFrame> FrameStore::get(std::int64_t run_id, std::int64_t k) {
  return db_.read([&](Connection& c) -> std::optional<SnapshotFrame> {
    auto& q =
        c.prepared("SELECT frame FROM run_frames WHERE run_id = ? ORDER BY step LIMIT 1 OFFSET ?");
    q.bind(1, run_id);
    q.bind(2, k);
    if (!q.executeStep()) return std::nullopt;
    const auto col = q.getColumn(0);
    std::string bytes(static_cast<const char*>(col.getBlob()), std::size_t(col.getBytes()));
    q.reset();
    return snapshot::decode_frame(bytes);
  });
}

}  // namespace granlab::daemon
