// A run's spool directory, on storage that granlabd and the cluster's nodes share: what the
// Slurm executor gives granlab-sim (the scene; a stored settled layer or a chained run's start
// state) and what the worker leaves for the daemon to ingest (samples, checkpoint, progress,
// result). Files the daemon reads whole are written to a temporary name, synced and renamed,
// so it never reads half of one; the samples file is appended to, and its checkpoint or result
// says how many of its records count (a job killed after it wrote more keeps the rest out).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/cycle_averages.hpp"
#include "engine/estimate.hpp"
#include "engine/initial_packing.hpp"
#include "engine/run_driver.hpp"
#include "engine/sample.hpp"
#include "engine/settled_layer.hpp"

namespace granlab::spool {

namespace fs = std::filesystem;

struct RunSpool {
  fs::path dir;
  fs::path scene() const { return dir / "scene.json"; }
  fs::path resolution() const { return dir / "resolution.json"; }        // in: resolved_scene.hpp
  fs::path settled_layer() const { return dir / "settled_layer.json"; }  // in: start from it
  fs::path initial_state() const { return dir / "initial_state.json"; }  // in: a chain's start
  fs::path samples() const { return dir / "samples.bin"; }
  fs::path checkpoint() const { return dir / "checkpoint.bin"; }
  fs::path progress() const { return dir / "progress.json"; }
  fs::path result() const { return dir / "result.json"; }
  fs::path layer_out() const { return dir / "settled_out.json"; }  // out: the layer it settled
  fs::path log() const { return dir / "worker.log"; }              // the job's stdout/stderr
  fs::path frames() const { return dir / "frames"; }  // out: frame-STEP.bin (snapshot_codec)
};

// Writes `bytes` to path.tmp, fsyncs it and renames it over `path`.
void write_file_atomic(const fs::path& path, std::string_view bytes);
std::string read_file(const fs::path& path);  // throws std::runtime_error naming the path
std::optional<std::string> read_file_if_present(const fs::path& path);

// Samples as fixed 80-byte records (ten 8-byte little-endian fields, doubles as their bits).
inline constexpr std::size_t kSampleRecordBytes = 80;
std::int64_t sample_records(const fs::path& path);  // whole records in the file (0: none)
std::vector<Sample> read_samples(const fs::path& path, std::int64_t first, std::int64_t count);

class SpoolSampleWriter final : public SampleSink {
 public:
  // Keeps the first `keep` records of an existing file (a resumed run's), drops the rest.
  SpoolSampleWriter(const fs::path& path, std::int64_t keep);
  ~SpoolSampleWriter() override;
  SpoolSampleWriter(const SpoolSampleWriter&) = delete;
  SpoolSampleWriter& operator=(const SpoolSampleWriter&) = delete;
  void on_sample(const Sample& s) override;
  void flush();  // written and synced: a checkpoint may count them
  std::int64_t count() const { return count_; }

 private:
  int fd_ = -1;
  fs::path path_;
  std::string buffer_;
  std::int64_t count_ = 0;
};

// Grains and layers as JSON with every double exact (shortest round-trip form).
nlohmann::json grains_json(const std::vector<GrainInit>& grains);
std::vector<GrainInit> grains_from_json(const nlohmann::json& j);
nlohmann::json settled_layer_json(const SettledLayer& layer);
SettledLayer settled_layer_from_json(const nlohmann::json& j);

// What a finished worker reports: the run's end (run_driver.hpp; status "completed",
// "stopped_by_watchdog" or "failed", the RunStatus names) and how many samples it wrote.
struct SpoolResult {
  RunEnd end;
  std::int64_t samples = 0;
};
nlohmann::json spool_result_json(const SpoolResult& r);
SpoolResult spool_result_from_json(const nlohmann::json& j);

}  // namespace granlab::spool
