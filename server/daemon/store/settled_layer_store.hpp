// Settled layers (engine/settled_layer.hpp) in the database, one per settle key and engine
// version: the runs of a sweep or an f_c search settle their layer once. The grains are a blob
// of little-endian IEEE doubles, x, y, vx, vy, w, radius per grain: exact, no text round trip.
// A spring scene's layer also keeps its springs (ContactHistory): little-endian, the two
// counts, then the pair keys and forces, then the bottom keys and forces.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/settled_layer.hpp"
#include "store/database.hpp"

namespace granlab::daemon {

inline constexpr std::size_t kSettledValuesPerGrain = 6;

std::vector<unsigned char> encode_grains(const std::vector<GrainInit>& grains);
// Empty when the blob is not `count` grains of kSettledValuesPerGrain doubles.
std::optional<std::vector<GrainInit>> decode_grains(const std::vector<unsigned char>& blob,
                                                    std::int64_t count);

std::vector<unsigned char> encode_springs(const ContactHistory& springs);
// Empty when the blob is not a whole encoding.
std::optional<ContactHistory> decode_springs(const std::vector<unsigned char>& blob);

struct SettledLayerLookup {
  std::optional<SettledLayer> layer;
  std::string defect;  // a stored row that does not decode: why (the layer is then empty)
};

class SettledLayerStore {
 public:
  explicit SettledLayerStore(Database& db) : db_(db) {}
  SettledLayerLookup find(const std::string& key, int engine_version);
  // Stores the layer, replacing a row of the same key and engine version.
  void put(const SettledLayer& layer, int engine_version);
  std::int64_t count();

 private:
  Database& db_;
};

}  // namespace granlab::daemon
