#include "sim/csv_series_sink.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace granlab {

CsvSeriesSink::CsvSeriesSink(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  std::fputs("step,time,cycle,e_kin,t_gran,e_rot,vx_mean,vy_mean,y_mean,contacts\n", file_);
}

CsvSeriesSink::~CsvSeriesSink() {
  if (file_) std::fclose(file_);
}

void CsvSeriesSink::on_sample(const Sample& s) {
  std::fprintf(file_, "%lld,%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%lld\n",
               static_cast<long long>(s.step), s.time, s.cycle, s.e_kin, s.t_gran, s.e_rot,
               s.vx_mean, s.vy_mean, s.y_mean, static_cast<long long>(s.contacts));
}

void CsvSeriesSink::close() {
  if (!file_) return;
  const bool failed = std::ferror(file_) != 0;
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (failed || rc != 0) throw std::runtime_error("writing " + path_ + " failed");
}

}  // namespace granlab
