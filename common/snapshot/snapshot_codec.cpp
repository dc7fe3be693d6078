#include "snapshot/snapshot_codec.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace granlab::snapshot {

namespace {

constexpr std::uint32_t kMagic = 0x46524d31;  // "FRM1"

struct Writer {
  std::string out;
  template <class T>
  void put(T v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void put_all(const std::vector<T>& v) {
    put(std::uint64_t(v.size()));
    out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
};

struct Reader {
  std::string_view in;
  template <class T>
  T get() {
    if (in.size() < sizeof(T)) throw std::runtime_error("a frame's bytes end too early");
    T v;
    std::memcpy(&v, in.data(), sizeof v);
    in.remove_prefix(sizeof v);
    return v;
  }
  template <class T>
  std::vector<T> get_all() {
    const auto n = get<std::uint64_t>();
    if (n > in.size() / sizeof(T)) throw std::runtime_error("a frame's bytes end too early");
    std::vector<T> v(n);
    std::memcpy(v.data(), in.data(), n * sizeof(T));
    in.remove_prefix(n * sizeof(T));
    return v;
  }
};

}  // namespace

std::string encode_frame(const SnapshotFrame& f) {
  Writer w;
  w.put(kMagic);
  w.put(f.step);
  w.put(f.time);
  w.put(std::int64_t(f.cycle));
  w.put(f.phase);
  w.put(std::int64_t(f.lab_frame));
  w.put(f.container_x);
  w.put(f.container_vx);
  for (const auto* v : {&f.x, &f.y, &f.vx, &f.vy, &f.w, &f.radius, &f.mass}) w.put_all(*v);
  w.put_all(f.contacts);
  w.put_all(f.bottom_x);
  w.put(f.bottom_radius);
  return w.out;
}

SnapshotFrame decode_frame(std::string_view bytes) {
  Reader r{bytes};
  if (r.get<std::uint32_t>() != kMagic) throw std::runtime_error("not a granlab frame");
  SnapshotFrame f;
  f.step = r.get<std::int64_t>();
  f.time = r.get<double>();
  f.cycle = int(r.get<std::int64_t>());
  f.phase = r.get<double>();
  f.lab_frame = r.get<std::int64_t>() != 0;
  f.container_x = r.get<double>();
  f.container_vx = r.get<double>();
  for (auto* v : {&f.x, &f.y, &f.vx, &f.vy, &f.w, &f.radius, &f.mass}) *v = r.get_all<double>();
  f.contacts = r.get_all<int>();
  f.bottom_x = r.get_all<double>();
  f.bottom_radius = r.get<double>();
  if (!r.in.empty()) throw std::runtime_error("a frame's bytes go on past its end");
  const std::size_t n = f.x.size();
  for (const auto* v : {&f.y, &f.vx, &f.vy, &f.w, &f.radius, &f.mass})
    if (v->size() != n) throw std::runtime_error("a frame's arrays differ in length");
  if (f.contacts.size() != n) throw std::runtime_error("a frame's arrays differ in length");
  return f;
}

}  // namespace granlab::snapshot
