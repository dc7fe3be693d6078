#include "engine/drive_checkpoint.hpp"

#include <cstring>
#include <type_traits>
#include <vector>

#include "engine/engine_version.hpp"

namespace granlab {

namespace {

constexpr char kMagic[8] = {'G', 'L', 'D', 'R', 'I', 'V', 'E', 'C'};
// Bumped whenever the layout below changes: an older image is refused, never misread, unless
// this engine reads it. Format 2 added the tangential springs at the end; a format-1 image is
// read as one without springs (a viscous run's: its bits are the same).
constexpr std::uint32_t kFormat = 2;

// FNV-1a over the bytes before it: catches a torn or bit-flipped image, not an attacker.
std::uint64_t checksum(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put(const std::string& s) {
    put(std::uint64_t(s.size()));
    out_ += s;
  }
  template <class T>
  void put(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(std::uint64_t(v.size()));
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string finish() {
    put(checksum(out_));
    return std::move(out_);
  }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(std::string_view in) : in_(in) {}
  template <class T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    std::memcpy(&v, take(sizeof v), sizeof v);
  }
  void get(std::string& s) {
    const std::size_t n = length(1);
    s.assign(take(n), n);
  }
  template <class T>
  void get(std::vector<T>& v) {
    const std::size_t n = length(sizeof(T));
    v.resize(n);
    if (n) std::memcpy(v.data(), take(n * sizeof(T)), n * sizeof(T));
  }
  std::size_t left() const { return in_.size() - at_; }

 private:
  std::size_t length(std::size_t item) {
    std::uint64_t n = 0;
    get(n);
    if (n > left() / item) throw CheckpointRefused("checkpoint truncated: a length beyond its end");
    return std::size_t(n);
  }
  const char* take(std::size_t n) {
    if (n > left()) throw CheckpointRefused("checkpoint truncated");
    const char* p = in_.data() + at_;
    at_ += n;
    return p;
  }
  std::string_view in_;
  std::size_t at_ = 0;
};

// One list of fields for both directions, so the two cannot drift apart.
template <class Io, class Grains, class Check>
void fields(Io& io, Grains& g, Check& c, std::uint32_t format) {
  for (auto* v : {&g.x, &g.y, &g.vx, &g.vy, &g.w, &g.fx, &g.fy, &g.torque, &g.radius, &g.mass,
                  &g.inv_mass, &g.inv_inertia})
    io(*v);
  io(g.pushed);
  io(c.sim.step);
  io(c.sim.history);
  io(c.sim.contacts);
  io(c.settle_key);
  io(c.total_drive_steps);
  io(c.samples);
  io(c.last_check);
  io(c.measured);
  io(c.watchdog);
  io(c.averages.cycles);
  io(c.averages.sum_e);
  io(c.averages.sum_t);
  io(c.solid.current);
  for (auto& q : c.solid.quarters) {
    io(q.index);
    io(q.x);
    io(q.y);
    io(q.e_sum);
    io(q.t_sum);
    io(q.e_max);
    io(q.t_max);
    io(q.samples);
  }
  io(c.convergence_cycle_seen);
  io(c.settle_steps);
  io(c.settle_reused);
  io(c.reused_settle_steps);
  io(c.reused_settle_cpu_seconds);
  io(c.settle_phase);
  io(c.transient_phase);
  io(c.measured_phase);
  io(c.cpu_seconds);
  io(c.wall_seconds);
  io(c.drive_wall_seconds);
  io(c.neighbor_builds);
  io(c.two_step_sweeps);
  if (format >= 2) {
    io(c.sim.springs.pair_keys);
    io(c.sim.springs.pair_force);
    io(c.sim.springs.bottom_keys);
    io(c.sim.springs.bottom_force);
  }
}

}  // namespace

std::string encode_checkpoint(const DriveCheckpoint& c) {
  Writer w;
  for (char m : kMagic) w.put(m);
  w.put(kFormat);
  w.put(std::int32_t(c.engine_version));
  auto io = [&](const auto& v) { w.put(v); };
  fields(io, c.sim.state, c, kFormat);
  return w.finish();
}

DriveCheckpoint decode_checkpoint(std::string_view bytes) {
  if (bytes.size() < sizeof kMagic + 8 + 8 || std::memcmp(bytes.data(), kMagic, sizeof kMagic))
    throw CheckpointRefused("not a granlab drive checkpoint");
  const std::string_view body = bytes.substr(0, bytes.size() - 8);
  std::uint64_t sum = 0;
  std::memcpy(&sum, bytes.data() + body.size(), 8);
  Reader r(body.substr(sizeof kMagic));
  std::uint32_t format = 0;
  std::int32_t version = 0;
  r.get(format);
  r.get(version);
  if (format != kFormat && format != 1)
    throw CheckpointRefused("checkpoint format " + std::to_string(format) + ", this engine reads " +
                            "1 to " + std::to_string(kFormat));
  if (version != kEngineVersion)
    throw CheckpointRefused("checkpoint of engine version " + std::to_string(version) +
                            ", this engine is version " + std::to_string(kEngineVersion));
  if (sum != checksum(body)) throw CheckpointRefused("checkpoint corrupted: checksum mismatch");
  DriveCheckpoint c;
  c.engine_version = version;
  auto io = [&](auto& v) { r.get(v); };
  fields(io, c.sim.state, c, format);
  if (r.left()) throw CheckpointRefused("checkpoint has bytes after its end");
  const std::size_t n = c.sim.state.x.size();
  for (const auto* v : {&c.sim.state.y, &c.sim.state.vx, &c.sim.state.vy, &c.sim.state.w,
                        &c.sim.state.fx, &c.sim.state.fy, &c.sim.state.torque, &c.sim.state.radius,
                        &c.sim.state.mass, &c.sim.state.inv_mass, &c.sim.state.inv_inertia})
    if (v->size() != n) throw CheckpointRefused("checkpoint's grain arrays differ in length");
  if (c.sim.state.pushed.size() != n)
    throw CheckpointRefused("checkpoint's grain arrays differ in length");
  if (c.sim.springs.pair_keys.size() != c.sim.springs.pair_force.size() ||
      c.sim.springs.bottom_keys.size() != c.sim.springs.bottom_force.size())
    throw CheckpointRefused("checkpoint's springs and their keys differ in number");
  return c;
}

}  // namespace granlab
