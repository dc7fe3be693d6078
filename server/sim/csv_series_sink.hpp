// Writes the engine's samples as CSV, one row per sample, full double precision.
#pragma once

#include <cstdio>
#include <string>

#include "engine/sample.hpp"

namespace granlab {

class CsvSeriesSink final : public SampleSink {
 public:
  explicit CsvSeriesSink(const std::string& path);  // throws std::runtime_error
  ~CsvSeriesSink() override;
  CsvSeriesSink(const CsvSeriesSink&) = delete;
  CsvSeriesSink& operator=(const CsvSeriesSink&) = delete;

  void on_sample(const Sample& s) override;
  void close();  // flushes; throws if the data did not reach the file

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
};

}  // namespace granlab
