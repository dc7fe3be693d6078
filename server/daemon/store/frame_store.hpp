// The particle frames of a run (the run_frames table), one row per frame, keyed by its drive
// step; their index k is their order in time.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "engine/snapshot.hpp"
#include "store/database.hpp"

namespace granlab::daemon {

struct FrameInfo {
  std::int64_t k = 0, step = 0;
  double time = 0, phase = 0;
  int cycle = 0, grains = 0;
};

class FrameStore {
 public:
  explicit FrameStore(Database& db) : db_(db) {}
  void put(std::int64_t run_id, const SnapshotFrame& f);  // replaces the frame of its step
  void erase(std::int64_t run_id);                        // every frame of the run
  std::vector<FrameInfo> list(std::int64_t run_id);
  std::optional<SnapshotFrame> get(std::int64_t run_id, std::int64_t k);

 private:
  Database& db_;
};

}  // namespace granlab::daemon
