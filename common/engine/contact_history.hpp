// What a tangential spring remembers of its contacts, in a form that no neighbour list owns:
// for each contact touching at the last force evaluation, its identity and its spring. This is
// what checkpoints, settled layers and the Slurm spool carry (the kernel keeps the springs by
// list slot, spring_slots.hpp, and moves them over at every list build).
//
// A contact's identity never depends on the list: grain indices never change after packing,
// and a bottom sphere is named by its index in the row (0 .. spheres - 1, periodic), which a
// wrap of the grain's x does not change. The flat wall has one contact per grain (sphere 0).
#pragma once

#include <cstdint>
#include <vector>

namespace granlab {

// Grain pair i < j, or grain i with bottom sphere b: (i << 32) | j, (i << 32) | b. Sorted keys
// sort by (i, j), the order of the lists.
inline constexpr std::uint64_t contact_key(std::uint32_t i, std::uint32_t other) {
  return std::uint64_t(i) << 32 | other;
}

struct ContactHistory {
  // The elastic tangential force of each spring (N, along s = z x n on grain i; the spring's
  // force is -k_t xi, kept as the force: tangential_spring.hpp says why), by key in the list's
  // order: by grain i, then j for pairs; a grain's bottom spheres as its list has them.
  std::vector<std::uint64_t> pair_keys;
  std::vector<double> pair_force;
  std::vector<std::uint64_t> bottom_keys;
  std::vector<double> bottom_force;

  bool empty() const { return pair_keys.empty() && bottom_keys.empty(); }
  std::size_t size() const { return pair_keys.size() + bottom_keys.size(); }
  bool operator==(const ContactHistory&) const = default;
};

}  // namespace granlab
