// Candidate contacts, rebuilt only when some grain may have moved half a skin: grain pairs
// within r_i + r_j + skin (binned by 2 r_max + skin), and grains within reach of the bottom with the glued spheres they may
// touch. Periodic in x, unbounded in y: grains are binned into columns of the channel and
// each column is sorted by height, so a layer thrown arbitrarily high costs nothing more.
//
// The lists are flat and sorted by (i, j): the force loop is one predictable loop, and the
// order in which contacts are summed depends only on which grains touch, never on when the
// list was built or on the skin. The skin is a pure speed knob, results do not depend on it.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/grain_state.hpp"
#include "scene/scene.hpp"

namespace granlab {

struct BottomGeometry {
  BottomKind kind = BottomKind::none;
  double radius = 0;   // glued spheres
  double spacing = 0;  // centres at ((k + 1/2) spacing, 0), k any integer
};

class NeighborList {
 public:
  void configure(double length, double radius_max, double skin, const BottomGeometry& bottom);

  // Positions may be unwrapped (x outside [0, L)); each pair carries its image shift.
  void build(const GrainState& state);

  // `max_step_displacement`: an upper bound on how far any grain moved this step.
  void add_travel(double max_step_displacement) { travelled_ += max_step_displacement; }
  // Two grains each moved at most `travelled_`: the lists hold while 2 travelled < skin.
  bool needs_rebuild() const { return 2.0 * travelled_ >= skin_; }
  // Whether the lists would still hold after every grain moved up to `move` more.
  bool holds_after(double move) const { return 2.0 * (travelled_ + move) < skin_; }
  // The bound on any grain's move since the build, and the largest |x| or |y| at the build.
  double travelled() const { return travelled_; }
  double coordinate_max() const { return coordinate_max_; }

  std::size_t pair_count() const { return pair_i.size(); }
  std::size_t bottom_pair_count() const { return bottom_i.size(); }
  std::int64_t builds() const { return builds_; }
  double skin() const { return skin_; }
  double length() const { return length_; }

  // Grain pairs, i < j: dx = x_i - x_j + pair_image · L. The image is −1, 0 or +1 (positions
  // are wrapped every few thousand steps). The force kernel turns each pair into its own
  // record with the shift as a double (ContactCandidates::PairRecord), once per build.
  std::vector<std::uint32_t> pair_i, pair_j;
  std::vector<std::int8_t> pair_image;
  // Grain-bottom candidates: grain bottom_i with the glued sphere centred at (bottom_x, 0);
  // for a flat wall only bottom_i is used.
  std::vector<std::uint32_t> bottom_i;
  std::vector<double> bottom_x;
  // The bottom sphere's index in the row, 0 .. spheres - 1 whatever image bottom_x is of (0 for
  // a flat wall): a contact's identity for the tangential springs (contact_history.hpp).
  std::vector<std::uint32_t> bottom_sphere;
  // pair_start[g]: the first pair whose i >= g (size n + 1); bottom_start likewise. The pairs
  // of grains [a, b) are [pair_start[a], pair_start[b]): the force loop can run by grain range.
  std::vector<std::uint32_t> pair_start, bottom_start;

 private:
  void collect_pairs(const GrainState& s);
  void collect_bottom(const GrainState& s);
  static void index_starts(const std::vector<std::uint32_t>& first, std::size_t n,
                           std::vector<std::uint32_t>& start);

  double length_ = 0, cutoff_ = 0, skin_ = 0;
  int columns_ = 0;  // 0: channel too short for three columns, all pairs are tested
  BottomGeometry bottom_;
  double travelled_ = 0, coordinate_max_ = 0;
  std::int64_t builds_ = 0;
  struct Candidate {
    std::uint64_t key;  // i << 32 | j
    std::int8_t image;
  };
  std::vector<Candidate> candidates_;
  std::vector<double> wrapped_x_;
  std::vector<std::uint32_t> order_, column_start_, fill_;
};

}  // namespace granlab
