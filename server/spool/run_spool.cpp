#include "run_spool.hpp"

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

namespace granlab::spool {

static_assert(std::endian::native == std::endian::little, "spool records are little-endian");

namespace {

[[noreturn]] void fail(const std::string& what, const fs::path& path) {
  throw std::runtime_error(what + " " + path.string() + ": " + std::strerror(errno));
}

void write_all(int fd, std::string_view bytes, const fs::path& path) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", path);
    }
    bytes.remove_prefix(std::size_t(n));
  }
}

// JSON has no NaN (a one-cycle estimate's sigma): null stands for it.
nlohmann::json number(double v) {
  return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
}
double number_of(const nlohmann::json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}
nlohmann::json estimate_json(const Estimate& e) {
  return {{"value", number(e.value)}, {"sigma", number(e.sigma)}, {"count", e.count}};
}
Estimate estimate_of(const nlohmann::json& j) {
  return {number_of(j.at("value")), number_of(j.at("sigma")), j.at("count").get<int>()};
}

}  // namespace

void write_file_atomic(const fs::path& path, std::string_view bytes) {
  const fs::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create", tmp);
  write_all(fd, bytes, tmp);
  if (::fsync(fd) != 0) fail("cannot sync", tmp);
  ::close(fd);
  fs::rename(tmp, path);
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot read", path);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::optional<std::string> read_file_if_present(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  return read_file(path);
}

std::int64_t sample_records(const fs::path& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  return ec ? 0 : std::int64_t(size / kSampleRecordBytes);
}

namespace {
constexpr int kFields = 10;
void encode(const Sample& s, char* out) {
  const std::int64_t ints[] = {s.step, std::int64_t(s.cycle), s.contacts};
  const double reals[] = {s.time, s.e_kin, s.t_gran, s.e_rot, s.vx_mean, s.vy_mean, s.y_mean};
  std::memcpy(out, &ints[0], 8);
  std::memcpy(out + 8, &reals[0], 8);
  std::memcpy(out + 16, &ints[1], 8);
  std::memcpy(out + 24, &reals[1], 6 * 8);
  std::memcpy(out + 72, &ints[2], 8);
}
Sample decode(const char* in) {
  Sample s;
  std::int64_t cycle = 0;
  std::memcpy(&s.step, in, 8);
  std::memcpy(&s.time, in + 8, 8);
  std::memcpy(&cycle, in + 16, 8);
  double reals[6];
  std::memcpy(reals, in + 24, 6 * 8);
  std::memcpy(&s.contacts, in + 72, 8);
  s.cycle = int(cycle);
  s.e_kin = reals[0];
  s.t_gran = reals[1];
  s.e_rot = reals[2];
  s.vx_mean = reals[3];
  s.vy_mean = reals[4];
  s.y_mean = reals[5];
  return s;
}
static_assert(kFields * 8 == kSampleRecordBytes);
}  // namespace

std::vector<Sample> read_samples(const fs::path& path, std::int64_t first, std::int64_t count) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot read", path);
  in.seekg(std::streamoff(first * std::int64_t(kSampleRecordBytes)));
  std::vector<Sample> out;
  out.reserve(std::size_t(count));
  char record[kSampleRecordBytes];
  for (std::int64_t k = 0; k < count; ++k) {
    if (!in.read(record, kSampleRecordBytes))
      throw std::runtime_error(path.string() + " holds " + std::to_string(first + k) +
                               " samples, " + std::to_string(first + count) + " were reported");
    out.push_back(decode(record));
  }
  return out;
}

SpoolSampleWriter::SpoolSampleWriter(const fs::path& path, std::int64_t keep) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) fail("cannot open", path);
  if (sample_records(path) < keep)
    throw std::runtime_error(path.string() + " holds fewer samples than its checkpoint counts (" +
                             std::to_string(keep) + ")");
  const off_t end = off_t(keep * std::int64_t(kSampleRecordBytes));
  if (::ftruncate(fd_, end) != 0 || ::lseek(fd_, end, SEEK_SET) < 0) fail("cannot truncate", path);
  count_ = keep;
}

SpoolSampleWriter::~SpoolSampleWriter() {
  try {
    flush();
  } catch (...) {
    // A destructor must not throw; the result (written after an explicit flush) counts.
  }
  if (fd_ >= 0) ::close(fd_);
}

void SpoolSampleWriter::on_sample(const Sample& s) {
  const std::size_t at = buffer_.size();
  buffer_.resize(at + kSampleRecordBytes);
  encode(s, buffer_.data() + at);
  ++count_;
  if (buffer_.size() >= (1u << 20)) {
    write_all(fd_, buffer_, path_);
    buffer_.clear();
  }
}

void SpoolSampleWriter::flush() {
  write_all(fd_, buffer_, path_);
  buffer_.clear();
  if (::fsync(fd_) != 0) fail("cannot sync", path_);
}

nlohmann::json grains_json(const std::vector<GrainInit>& grains) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& g : grains) a.push_back({g.x, g.y, g.radius, g.vx, g.vy, g.w});
  return a;
}

std::vector<GrainInit> grains_from_json(const nlohmann::json& j) {
  std::vector<GrainInit> out;
  out.reserve(j.size());
  for (const auto& g : j)
    out.push_back({g.at(0).get<double>(), g.at(1).get<double>(), g.at(2).get<double>(),
                   g.at(3).get<double>(), g.at(4).get<double>(), g.at(5).get<double>()});
  return out;
}

nlohmann::json settled_layer_json(const SettledLayer& l) {
  nlohmann::json j = {{"key", l.key},
                      {"grains", grains_json(l.grains)},
                      {"settle_steps", l.settle_steps},
                      {"settle_cpu_seconds", l.settle_cpu_seconds},
                      {"peak_speed", l.peak_speed},
                      {"start_speed", l.start_speed}};
  // A spring scene's layer drives bit for bit only with its springs (settled_layer.hpp).
  if (!l.springs.empty())
    j["springs"] = {{"pair_keys", l.springs.pair_keys},
                    {"pair_force", l.springs.pair_force},
                    {"bottom_keys", l.springs.bottom_keys},
                    {"bottom_force", l.springs.bottom_force}};
  return j;
}

SettledLayer settled_layer_from_json(const nlohmann::json& j) {
  SettledLayer l;
  l.key = j.at("key").get<std::string>();
  l.grains = grains_from_json(j.at("grains"));
  l.settle_steps = j.at("settle_steps").get<std::int64_t>();
  l.settle_cpu_seconds = j.at("settle_cpu_seconds").get<double>();
  l.peak_speed = j.at("peak_speed").get<double>();
  l.start_speed = j.at("start_speed").get<double>();
  if (j.contains("springs")) {
    const nlohmann::json& h = j.at("springs");
    l.springs.pair_keys = h.at("pair_keys").get<std::vector<std::uint64_t>>();
    l.springs.pair_force = h.at("pair_force").get<std::vector<double>>();
    l.springs.bottom_keys = h.at("bottom_keys").get<std::vector<std::uint64_t>>();
    l.springs.bottom_force = h.at("bottom_force").get<std::vector<double>>();
  }
  return l;
}

nlohmann::json spool_result_json(const SpoolResult& r) {
  const RunEnd& e = r.end;
  nlohmann::json cycles = nlohmann::json::array();
  for (const auto& c : e.cycles)
    cycles.push_back({c.cycle, c.samples, number(c.e_kin), number(c.t_gran)});
  return {{"status", to_string(e.status)},
          {"error", e.error},
          {"steps", e.steps},
          {"samples", r.samples},
          {"cpu_seconds", e.cpu_seconds},
          {"wall_seconds", e.wall_seconds},
          {"summary", e.summary},
          {"cycles", cycles},
          {"e_kin", estimate_json(e.e_kin)},
          {"t_gran", estimate_json(e.t_gran)},
          {"final_state", grains_json(e.final_state)}};
}

SpoolResult spool_result_from_json(const nlohmann::json& j) {
  SpoolResult r;
  RunEnd& e = r.end;
  e.status = enum_from_stored<RunStatus>(j.at("status").get<std::string>(), "result.json status");
  e.error = j.at("error").get<std::string>();
  e.steps = j.at("steps").get<std::int64_t>();
  r.samples = j.at("samples").get<std::int64_t>();
  e.cpu_seconds = j.at("cpu_seconds").get<double>();
  e.wall_seconds = j.at("wall_seconds").get<double>();
  e.summary = j.at("summary");
  for (const auto& c : j.at("cycles"))
    e.cycles.push_back(
        {c.at(0).get<int>(), c.at(1).get<int>(), number_of(c.at(2)), number_of(c.at(3))});
  e.e_kin = estimate_of(j.at("e_kin"));
  e.t_gran = estimate_of(j.at("t_gran"));
  e.final_state = grains_from_json(j.at("final_state"));
  return r;
}

}  // namespace granlab::spool
