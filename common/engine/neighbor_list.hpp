// Verlet list of grain pairs within 2 r_max + skin, periodic in x and unbounded in y: grains
// are binned into columns of the channel and each column is sorted by height, so a layer
// thrown arbitrarily high costs nothing more. Half list in CSR form (each pair once, stored
// at its lower index) with the periodic image shift of each pair recorded at build time.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/grain_state.hpp"

namespace granlab {

class NeighborList {
 public:
  void configure(double length, double radius_max, double skin);

  // Wraps x into [0, L) and rebuilds. Resets the travel budget.
  void build(GrainState& state);

  // `max_step_displacement`: an upper bound on how far any grain moved this step.
  void add_travel(double max_step_displacement) { travelled_ += max_step_displacement; }
  // Two grains each moved at most `travelled_`: the list is valid while 2 * travelled < skin.
  bool needs_rebuild() const { return 2.0 * travelled_ >= skin_; }

  std::size_t pair_count() const { return partner.size(); }
  std::int64_t builds() const { return builds_; }
  double skin() const { return skin_; }

  std::vector<std::uint32_t> first;    // pairs of grain i: [first[i], first[i+1])
  std::vector<std::uint32_t> partner;  // j > i in position order of the build
  std::vector<double> shift;           // dx = x_i - x_j + shift

 private:
  void build_columns(const GrainState& s);
  void build_all_pairs(const GrainState& s);
  void push_pair(std::uint32_t i, std::uint32_t j, double shift_x);

  double length_ = 0, cutoff_ = 0, skin_ = 0;
  int columns_ = 0;
  double travelled_ = 0;
  std::int64_t builds_ = 0;
  // Scratch, kept to avoid reallocating.
  std::vector<std::uint32_t> order_, column_start_;
  std::vector<std::vector<std::uint32_t>> by_grain_;
  std::vector<std::vector<double>> shift_by_grain_;
};

}  // namespace granlab
