// The sampled time series: one `samples` row per engine sample, appended in batches (one
// transaction per batch: SQLite's cost is per commit, not per row), and read back by run.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "engine/sample.hpp"
#include "store/database.hpp"

namespace granlab::daemon {

// A sample's rowid: its run's range, then its index in the run.
inline constexpr std::int64_t kMaxSamplesPerRun = std::int64_t(1) << 32;
inline std::int64_t sample_id(std::int64_t run_id, std::int64_t index) {
  return run_id * kMaxSamplesPerRun + index;
}

// The columns a series query may ask for, in table order.
const std::vector<std::string>& series_columns();

struct SeriesQuery {
  std::int64_t run_id = 0;
  std::vector<std::string> columns;  // a subset of series_columns(); "step" always comes first
  std::int64_t every = 1;            // every N-th sample
};

struct SeriesTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

class SeriesStore {
 public:
  explicit SeriesStore(Database& db) : db_(db) {}
  // `first`: the index in the run of samples[0] (the sink counts them). `also` runs in the
  // same transaction (a checkpoint stored with the samples up to it).
  void append(std::int64_t run_id, std::int64_t first, std::span<const Sample> samples,
              const std::function<void(Connection&)>& also = {});
  SeriesTable read(const SeriesQuery& q);
  // Samples first … first + count - 1 of the run, as the engine emitted them (fewer if fewer
  // are stored).
  std::vector<Sample> samples(std::int64_t run_id, std::int64_t first, std::int64_t count);
  std::int64_t count(std::int64_t run_id);
  void erase(std::int64_t run_id);  // every sample of the run

 private:
  Database& db_;
};

// A SampleSink that buffers the engine's samples and appends them in batches: the engine
// thread pays one transaction per `batch` samples.
class StoreSampleSink final : public SampleSink {
 public:
  // `first`: the index of the first sample it will get (a resumed run's stored samples).
  StoreSampleSink(SeriesStore& store, std::int64_t run_id, std::size_t batch = 4096,
                  std::int64_t first = 0);
  void on_sample(const Sample& s) override;
  void flush(const std::function<void(Connection&)>& also = {});
  std::int64_t count() const { return written_ + std::int64_t(buffer_.size()); }

 private:
  SeriesStore& store_;
  std::int64_t run_id_;
  std::size_t batch_;
  std::vector<Sample> buffer_;
  std::int64_t written_ = 0;
};

}  // namespace granlab::daemon
