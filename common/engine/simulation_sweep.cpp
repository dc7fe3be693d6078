// Two steps per pass over a long layer (temporal blocking, as in stencil codes). One step
// reads 34,200 grains' state and lists from L3; here step n + 1 of a grain range follows
// step n of the next range at once, while both are in L1, so the state streams once per two
// steps. The bits are those of two single steps: every force sum is taken in the same order.
//
// Why it works: grains are stored in order of x (kOrderByXGrains), so every candidate pair
// (i < j) has j in the range of i or the next, except the ring pairs of the periodic channel,
// which join the first range to the last. A range's forces of a step are final once the
// range below it and itself are done; at step n + 1 the first range must wait for the ring
// pairs, which need the last range at step n + 1, and those pairs come before the range
// below the last in the last range's sums. So the first range's step n + 1 is split around
// its ring pairs, and the last two ranges' step n + 1 waits for the end of the pass.
#include <algorithm>
#include <cmath>

#include "engine/simulation.hpp"

namespace granlab {

// Whether every pair of the list joins a range to itself or the next (or the first to the
// last), and the most candidates (pairs and bottom) of one grain: at most that many contacts
// act on a grain while the list holds. Once per build, a pass over the lists.
void Simulation::check_list_for_sweeps() {
  checked_build_ = neighbors_.builds();
  const std::size_t n = state_.size(), g = grain_range_, ranges = (n + g - 1) / g;
  const std::uint32_t* pj = neighbors_.pair_j.data();
  bool ok = true;
  for (std::size_t r = 0; r < ranges && ok; ++r) {
    const std::size_t reach = std::min(n, (r + 2) * g), ring = (ranges - 1) * g;
    const std::size_t first = neighbors_.pair_start[r * g];
    const std::size_t last = neighbors_.pair_start[std::min(n, (r + 1) * g)];
    for (std::size_t k = first; k < last; ++k)
      if (pj[k] >= reach && !(r == 0 && pj[k] >= ring)) {
        ok = false;
        break;
      }
  }
  list_sweepable_ = ok;
  if (!ok) return;
  candidate_count_.assign(n, 0);
  for (std::size_t k = 0; k < neighbors_.pair_count(); ++k) {
    ++candidate_count_[neighbors_.pair_i[k]];
    ++candidate_count_[pj[k]];
  }
  for (std::uint32_t b : neighbors_.bottom_i) ++candidate_count_[b];
  max_candidates_ = *std::max_element(candidate_count_.begin(), candidate_count_.end());
}

// The list must still hold after step n's move, which is known only at the end of the pass:
// it is bounded instead. While no overlap has exceeded the watchdog's limit, a contact's
// overlap at step n is below limit · r_max + 2 dt V (V: the fastest grain's speed, last_move_
// / dt), its normal force below the law's bound at that overlap and a relative speed 2V
// (normal_bound: k_n times it plus gamma_max 2V for the linear law), its whole force below
// (1 + mu) times the normal force; at most max_candidates_ contacts act on a grain.
bool Simulation::sweep_holds() {
  if (tally_.overlap_excess > 0.0) return false;
  if (neighbors_.builds() != checked_build_) check_list_for_sweeps();
  if (!list_sweepable_) return false;
  const double dt = params_.dt, v = last_move_ / dt;
  const double overlap = force_params_.overlap_limit * radius_max_ + 2.0 * dt * v;
  const double normal = forces_->normal_force_bound(overlap, v);
  const double mu = std::max(force_params_.mu, force_params_.mu_wall);
  const double body = std::hypot(std::fabs(body_.gx) + std::fabs(body_.drive_x),
                                 std::fabs(body_.gy) + std::fabs(body_.drive_y));
  const double accel = double(max_candidates_) * (1.0 + mu) * normal / mass_min_ + body;
  sweep_move_ = last_move_ + dt * dt * accel;
  return neighbors_.holds_after(sweep_move_);
}

void Simulation::sweep_two_steps() {
  const std::size_t n = state_.size(), g = grain_range_, ranges = (n + g - 1) / g;
  const auto ring = std::uint32_t((ranges - 1) * g);  // first grain of the last range
  const BodyAcceleration a1 = body_at(step_), a2 = body_at(step_ + 1);
  TravelParts moved1{}, moved2{};
  ContactTally second{0, tally_.overlap_excess, step_ + 1};
  tally_.contacts = 0;
  tally_.step = step_;
  auto lo = [g](std::size_t r) { return r * g; };
  auto hi = [g, n](std::size_t r) { return std::min(n, (r + 1) * g); };
  auto step_two = [&](std::size_t r) {  // step n + 1 of a range whose forces can be final
    forces_->compute_grains(state_, neighbors_, lo(r), hi(r), second);
    integrator_->correct_and_predict_grains(state_, a2, lo(r), hi(r), moved2);
  };
  for (std::size_t r = 0; r < ranges; ++r) {
    forces_->compute_grains(state_, neighbors_, lo(r), hi(r), tally_);
    integrator_->correct_and_predict_grains(state_, a1, lo(r), hi(r), moved1);
    // Range r - 1 can take step n + 1: it and its partners (itself, range r) are at n + 1.
    if (r == 1)
      forces_->compute_grains_split(state_, neighbors_, lo(0), hi(0), ring, false, second);
    else if (r >= 2 && r - 1 <= ranges - 3)
      step_two(r - 1);
  }
  // The last range is at n + 1: the ring pairs, then the first range's bottom and step.
  forces_->compute_grains_split(state_, neighbors_, lo(0), hi(0), ring, true, second);
  integrator_->correct_and_predict_grains(state_, a2, lo(0), hi(0), moved2);
  step_two(ranges - 2);
  step_two(ranges - 1);
  add_travel(integrator_->travel(moved1));
  add_travel(integrator_->travel(moved2));
  tally_.contacts = second.contacts;
  tally_.overlap_excess = std::max(tally_.overlap_excess, second.overlap_excess);
  ++sweeps_;
}

}  // namespace granlab
