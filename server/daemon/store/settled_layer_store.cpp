#include "store/settled_layer_store.hpp"

#include <bit>
#include <cstring>

#include "store/job_types.hpp"

namespace granlab::daemon {

namespace {

void put_double(unsigned char* out, double v) {
  std::uint64_t u = std::bit_cast<std::uint64_t>(v);
  for (int b = 0; b < 8; ++b, u >>= 8) out[b] = static_cast<unsigned char>(u & 0xff);
}

double get_double(const unsigned char* in) {
  std::uint64_t u = 0;
  for (int b = 7; b >= 0; --b) u = (u << 8) | in[b];
  return std::bit_cast<double>(u);
}

void put_u64(std::vector<unsigned char>& out, std::uint64_t u) {
  for (int b = 0; b < 8; ++b, u >>= 8) out.push_back(static_cast<unsigned char>(u & 0xff));
}

std::uint64_t get_u64(const unsigned char* in) {
  std::uint64_t u = 0;
  for (int b = 7; b >= 0; --b) u = (u << 8) | in[b];
  return u;
}

}  // namespace

std::vector<unsigned char> encode_springs(const ContactHistory& h) {
  std::vector<unsigned char> out;
  put_u64(out, h.pair_keys.size());
  put_u64(out, h.bottom_keys.size());
  for (const auto* keys : {&h.pair_keys, &h.bottom_keys}) {
    const auto& force = keys == &h.pair_keys ? h.pair_force : h.bottom_force;
    for (std::size_t k = 0; k < keys->size(); ++k) {
      put_u64(out, (*keys)[k]);
      put_u64(out, std::bit_cast<std::uint64_t>(force[k]));
    }
  }
  return out;
}

std::optional<ContactHistory> decode_springs(const std::vector<unsigned char>& blob) {
  if (blob.size() < 16) return std::nullopt;
  const std::uint64_t pairs = get_u64(blob.data()), bottom = get_u64(blob.data() + 8);
  if (pairs > blob.size() / 16 || bottom > blob.size() / 16 ||
      blob.size() != 16 + 16 * (pairs + bottom))
    return std::nullopt;
  ContactHistory h;
  const unsigned char* at = blob.data() + 16;
  for (std::uint64_t k = 0; k < pairs + bottom; ++k, at += 16) {
    auto& keys = k < pairs ? h.pair_keys : h.bottom_keys;
    auto& force = k < pairs ? h.pair_force : h.bottom_force;
    keys.push_back(get_u64(at));
    force.push_back(std::bit_cast<double>(get_u64(at + 8)));
  }
  return h;
}

std::vector<unsigned char> encode_grains(const std::vector<GrainInit>& grains) {
  std::vector<unsigned char> blob(grains.size() * kSettledValuesPerGrain * 8);
  unsigned char* at = blob.data();
  for (const GrainInit& g : grains)
    for (double v : {g.x, g.y, g.vx, g.vy, g.w, g.radius}) {
      put_double(at, v);
      at += 8;
    }
  return blob;
}

std::optional<std::vector<GrainInit>> decode_grains(const std::vector<unsigned char>& blob,
                                                    std::int64_t count) {
  if (count < 0 || blob.size() != std::size_t(count) * kSettledValuesPerGrain * 8)
    return std::nullopt;
  std::vector<GrainInit> grains(static_cast<std::size_t>(count));
  const unsigned char* at = blob.data();
  for (GrainInit& g : grains)
    for (double* v : {&g.x, &g.y, &g.vx, &g.vy, &g.w, &g.radius}) {
      *v = get_double(at);
      at += 8;
    }
  return grains;
}

SettledLayerLookup SettledLayerStore::find(const std::string& key, int engine_version) {
  return db_.read([&](Connection& c) {
    auto& q = c.prepared(
        "SELECT grains, state, settle_steps, settle_cpu_seconds, peak_speed, start_speed, "
        "springs FROM settled_layers WHERE settle_key = ? AND engine_version = ?");
    q.bind(1, key);
    q.bind(2, engine_version);
    SettledLayerLookup out;
    if (!q.executeStep()) return out;
    const std::int64_t count = q.getColumn(0).getInt64();
    const SQLite::Column state = q.getColumn(1);
    const auto* bytes = static_cast<const unsigned char*>(state.getBlob());
    const std::vector<unsigned char> blob(bytes, bytes + state.getBytes());
    auto grains = decode_grains(blob, count);
    if (!grains) {
      out.defect = std::to_string(blob.size()) + " bytes for " + std::to_string(count) +
                   " grains (" + std::to_string(kSettledValuesPerGrain * 8) + " bytes a grain)";
      return out;
    }
    SettledLayer l;
    if (!q.getColumn(6).isNull()) {
      const SQLite::Column column = q.getColumn(6);
      const auto* spring_bytes = static_cast<const unsigned char*>(column.getBlob());
      const std::vector<unsigned char> springs(spring_bytes, spring_bytes + column.getBytes());
      auto decoded = decode_springs(springs);
      if (!decoded) {
        out.defect = std::to_string(springs.size()) + " bytes of springs that do not decode";
        return out;
      }
      l.springs = std::move(*decoded);
    }
    l.key = key;
    l.grains = std::move(*grains);
    l.settle_steps = q.getColumn(2).getInt64();
    l.settle_cpu_seconds = q.getColumn(3).getDouble();
    l.peak_speed = q.getColumn(4).getDouble();
    l.start_speed = q.getColumn(5).getDouble();
    out.layer = std::move(l);
    return out;
  });
}

void SettledLayerStore::put(const SettledLayer& layer, int engine_version) {
  const std::vector<unsigned char> blob = encode_grains(layer.grains);
  const std::vector<unsigned char> springs = encode_springs(layer.springs);
  db_.write([&](Connection& c) {
    auto& q = c.prepared(
        "INSERT INTO settled_layers (settle_key, engine_version, grains, state, settle_steps, "
        "settle_cpu_seconds, peak_speed, start_speed, created, springs) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?) "
        "ON CONFLICT (settle_key, engine_version) DO UPDATE SET grains = excluded.grains, "
        "state = excluded.state, settle_steps = excluded.settle_steps, "
        "settle_cpu_seconds = excluded.settle_cpu_seconds, peak_speed = excluded.peak_speed, "
        "start_speed = excluded.start_speed, created = excluded.created, "
        "springs = excluded.springs");
    q.bind(1, layer.key);
    q.bind(2, engine_version);
    q.bind(3, std::int64_t(layer.grains.size()));
    q.bind(4, blob.data(), int(blob.size()));
    q.bind(5, layer.settle_steps);
    q.bind(6, layer.settle_cpu_seconds);
    q.bind(7, layer.peak_speed);
    q.bind(8, layer.start_speed);
    q.bind(9, utc_now());
    if (layer.springs.empty())
      q.bind(10);  // NULL: no springs
    else
      q.bind(10, springs.data(), int(springs.size()));
    q.exec();
  });
}

std::int64_t SettledLayerStore::count() {
  return db_.read([&](Connection& c) {
    auto& q = c.prepared("SELECT count(*) FROM settled_layers");
    q.executeStep();
    return q.getColumn(0).getInt64();
  });
}

}  // namespace granlab::daemon
