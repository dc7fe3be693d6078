// What the force loop reads of the neighbour list: one record per candidate (grain pairs and
// grain-bottom pairs), made once per list build, and among them the near ones, taken again
// whenever the grains may have closed the reach (near_candidates.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "engine/grain_state.hpp"
#include "engine/near_candidates.hpp"
#include "engine/neighbor_list.hpp"

namespace granlab {

// Tangential: the tangential law (tangential_*.hpp). One with springs gives each record the
// slot of its spring (its index in the whole list, kept by the near subsets' copies); one
// without adds nothing to the records.
template <class Law, class Tangential, BottomKind Bottom>
class ContactCandidates {
  struct NoSlot {};
  using Slot = std::conditional_t<Tangential::kHistory, std::uint32_t, NoSlot>;

 public:
  // A grain pair: its grains, its image shift (pair_image · L), its squared contact distance
  // (r_i + r_j)^2 and its laws' coefficients, which depend only on the two grains' masses and
  // radii. The same values the loop computed every step, so the same bits, in fewer loads.
  struct PairRecord {
    std::uint32_t i, j;
    double shift, reach2;
    typename Law::Pair coef;
    [[no_unique_address]] typename Tangential::Pair tan;
  };
  // A grain and the glued sphere centred at (bx, 0) (bx unused for a flat wall).
  struct BottomRecord {
    std::uint32_t i;
    [[no_unique_address]] Slot slot;  // in the padding: the record keeps its 16 bytes
    double bx;
  };
  // The records one step tests: [pair_start[a], pair_start[b]) are those of grains [a, b).
  struct View {
    const PairRecord* pairs;
    const std::uint32_t* pair_start;
    const BottomRecord* bottom;
    const std::uint32_t* bottom_start;
  };

  // Before a step's force calls, at its positions: takes the near subsets again unless they
  // hold while every grain moves up to `ahead` more (a two-step sweep's bound on its first
  // step). The reach then spans 4 ahead; past a quarter of the skin the step uses every record.
  void prepare(const GrainState& s, const NeighborList& nl, const typename Law::Params& law,
               const typename Tangential::Params& tan, double bottom_radius, double ahead) {
    refresh(s, nl, law, tan);
    near_ready_ = false;
    const double reach = std::max(kNearReach, 4.0 * ahead / nl.skin()) * nl.skin();
    if (reach > kNearReachMax * nl.skin()) return;
    if (!reach_.holds(nl.builds(), nl.travelled(), ahead)) take_near(s, nl, bottom_radius, reach);
    near_ready_ = reach_.holds(nl.builds(), nl.travelled(), ahead);
    prepared_at_ = nl.travelled();
    counts_.steps += near_ready_;
    counts_.sweeps += near_ready_ && ahead > 0.0;
  }

  // The near subsets when prepare() took them for this list at this step's travel, else all.
  View view(const GrainState& s, const NeighborList& nl, const typename Law::Params& law,
            const typename Tangential::Params& tan) {
    refresh(s, nl, law, tan);
    if (near_ready_ && prepared_at_ == nl.travelled() &&
        reach_.holds(nl.builds(), nl.travelled(), 0.0))
      return {near_pairs_.records(), near_pairs_.start(), near_bottom_.records(),
              near_bottom_.start()};
    return {pairs_.data(), nl.pair_start.data(), bottom_.data(), nl.bottom_start.data()};
  }

  const NearCounts& counts() const { return counts_; }

 private:
  // The records of the list's candidates, made again when the list was rebuilt.
  void refresh(const GrainState& s, const NeighborList& nl, const typename Law::Params& law,
               const typename Tangential::Params& tan) {
    if (&nl == list_ && nl.builds() == build_) return;
    list_ = &nl;
    build_ = nl.builds();
    near_ready_ = false;
    reach_.forget();
    pairs_.resize(nl.pair_count());
    for (std::size_t k = 0; k < nl.pair_count(); ++k) {
      const std::uint32_t i = nl.pair_i[k], j = nl.pair_j[k];
      const double rs = s.radius[i] + s.radius[j];
      const double inv_mass_sum = s.inv_mass[i] + s.inv_mass[j];
      pairs_[k] = {i,
                   j,
                   double(nl.pair_image[k]) * nl.length(),
                   rs * rs,
                   Law::pair(law, inv_mass_sum, s.radius[i], s.radius[j]),
                   Tangential::pair(tan, inv_mass_sum, std::uint32_t(k))};
    }
    bottom_.resize(nl.bottom_pair_count());
    for (std::size_t k = 0; k < nl.bottom_pair_count(); ++k) {
      Slot slot{};
      if constexpr (Tangential::kHistory) slot = std::uint32_t(k);
      bottom_[k] = {nl.bottom_i[k], slot, Bottom == BottomKind::glued_row ? nl.bottom_x[k] : 0.0};
    }
  }

  void take_near(const GrainState& s, const NeighborList& nl, double bottom_radius,
                 double reach) {
    const double* x = s.x.data();
    const double* y = s.y.data();
    const double* r = s.radius.data();
    const double c_max = nl.coordinate_max() + nl.travelled();  // no grain is farther out now
    const double keep = reach + near_rounding_slack(c_max, nl.skin());
    near_pairs_.take(pairs_.data(), pairs_.size(), s.size(), [&](const PairRecord& c) {
      const double dx = x[c.i] - x[c.j] + c.shift, dy = y[c.i] - y[c.j];
      const double far = r[c.i] + r[c.j] + keep;
      return dx * dx + dy * dy < far * far;
    });
    near_bottom_.take(bottom_.data(), bottom_.size(), s.size(), [&](const BottomRecord& b) {
      if constexpr (Bottom == BottomKind::glued_row) {
        const double dx = x[b.i] - b.bx, dy = y[b.i];
        const double far = r[b.i] + bottom_radius + keep;
        return dx * dx + dy * dy < far * far;
      } else {
        return y[b.i] < r[b.i] + keep;
      }
    });
    reach_.taken(nl.builds(), nl.travelled(), reach);
    ++counts_.takes;
  }

  // Near: within 1/16 of the skin, so taken again about every 1/16 of a list's life. The
  // anchor's shaken cycle under callgrind: 18.4, 16.4, 15.5 and 15.5·10⁹ instructions at 1/4,
  // 1/8, 1/16 and 1/32 (docs/PERFORMANCE.md).
  static constexpr double kNearReach = 0.0625, kNearReachMax = 0.25;

  std::vector<PairRecord> pairs_;
  std::vector<BottomRecord> bottom_;
  const NeighborList* list_ = nullptr;
  std::int64_t build_ = -1;
  NearCandidates<PairRecord> near_pairs_;
  NearCandidates<BottomRecord> near_bottom_;
  NearReach reach_;
  bool near_ready_ = false;
  double prepared_at_ = -1.0;
  NearCounts counts_;
};

}  // namespace granlab
