// The last checkpoint of each running run (engine/drive_checkpoint.hpp) in the run_checkpoints
// table, one row per run. A checkpoint is written in the transaction that stores the samples
// up to it (StoreSampleSink::flush), so after a crash the table and the series agree: the
// samples past the checkpoint's count are the ones its run will emit again.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "engine/drive_checkpoint.hpp"
#include "store/database.hpp"

namespace granlab::daemon {

struct StoredCheckpoint {
  std::int64_t run_id = 0;
  int engine_version = 0;
  std::int64_t step = 0;     // the drive step it was taken at
  std::int64_t samples = 0;  // samples of the run stored with it
  std::string bytes;         // encode_checkpoint()
  std::string created;       // UTC, ISO 8601
};

class CheckpointStore {
 public:
  explicit CheckpointStore(Database& db) : db_(db) {}
  // Inside the caller's write transaction: replaces the run's checkpoint.
  static void write(Connection& c, std::int64_t run_id, const DriveCheckpoint& checkpoint);
  std::optional<StoredCheckpoint> find(std::int64_t run_id);
  void drop(std::int64_t run_id);
  static void drop(Connection& c, std::int64_t run_id);

 private:
  Database& db_;
};

}  // namespace granlab::daemon
