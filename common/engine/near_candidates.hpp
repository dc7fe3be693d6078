// The candidates that can touch soon, a subset of the neighbour list's, so that the force loop
// tests fewer of them. A pair farther apart than r_i + r_j + reach now cannot touch before the
// two grains have travelled reach between them, and each grain moves at most the list's travel
// bound (NeighborList::travelled): until that bound has grown by reach / 2, leaving the pair out
// removes no contact (a grain and a bottom sphere, which does not move: reach). The subset keeps
// the list's order, so the contacts are summed in the same order: the same bits. In a gas few
// candidates are that close (docs/PERFORMANCE.md, "Testing only the near candidates").
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace granlab {

// A subset lives at most this many steps: the list is rebuilt at least as often (Simulation's
// wrap interval), and the take's slack covers the positions' rounding over that many steps.
inline constexpr std::int64_t kNearLifetimeSteps = 8192;

// What travel bounds leave out: each step rounds a coordinate c by up to 2^-53 |c|, and the
// distances are computed to a few ulps. Two grains, two coordinates, up to c_max + skin.
inline double near_rounding_slack(double coordinate_max, double skin) {
  return double(kNearLifetimeSteps + 8) * 4.0 * 0x1p-53 * (coordinate_max + skin);
}

// How the near subsets were used: takes, steps that used them (a two-step sweep counts once),
// and of those the sweeps. For tests and benchmarks.
struct NearCounts {
  std::int64_t takes = 0, steps = 0, sweeps = 0;
};

// When the subsets were taken, and whether they still hold.
class NearReach {
 public:
  // Whether subsets taken for this build still hold once every grain has moved up to `ahead`
  // beyond the list's travel bound `travelled`. The relative margin covers the rounding of the
  // travel sums; near_rounding_slack() that of the positions.
  bool holds(std::int64_t build, double travelled, double ahead) const {
    return build == build_ && 2.0 * (travelled + ahead - taken_at_) < reach_ * (1.0 - 1e-9);
  }
  void taken(std::int64_t build, double travelled, double reach) {
    build_ = build;
    taken_at_ = travelled;
    reach_ = reach;
  }
  void forget() { build_ = -1; }

 private:
  std::int64_t build_ = -1;
  double taken_at_ = 0, reach_ = 0;
};

// Record: a candidate record with its first grain in field i (records sorted by it).
template <class Record>
class NearCandidates {
 public:
  // Keeps the records for which near(record) holds, in their order.
  template <class Near>
  void take(const Record* all, std::size_t count, std::size_t grains, Near near) {
    if (near_.size() < count) near_.resize(count);  // never shrunk: no refill at each take
    start_.resize(grains + 1);
    std::size_t kept = 0, g = 0;
    for (std::size_t k = 0; k < count; ++k) {
      if (near(all[k])) {
        while (g <= all[k].i) start_[g++] = std::uint32_t(kept);
        near_[kept++] = all[k];
      }
    }
    while (g <= grains) start_[g++] = std::uint32_t(kept);
  }

  const Record* records() const { return near_.data(); }
  // start()[g]: the first kept record whose first grain is >= g (size grains + 1).
  const std::uint32_t* start() const { return start_.data(); }

 private:
  std::vector<Record> near_;
  std::vector<std::uint32_t> start_;
};

}  // namespace granlab
