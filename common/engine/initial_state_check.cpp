#include "engine/initial_state_check.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "engine/neighbor_list.hpp"
#include "scene/field_error.hpp"

namespace granlab {

namespace {

std::string at(std::size_t i) { return "initial_state[" + std::to_string(i) + "]"; }

std::string metres(double x) {
  std::ostringstream o;
  o << x << " m";
  return o.str();
}

std::string describe(const GrainInit& g) {
  std::ostringstream o;
  o << "x = " << g.x << ", y = " << g.y << ", radius = " << g.radius;
  return o.str();
}

// Enough errors to see the pattern; a badly broken file would otherwise list every grain.
constexpr std::size_t kMaxReported = 10;

}  // namespace

void check_initial_state(const Scene& s, const std::vector<GrainInit>& grains) {
  std::vector<FieldError> errors;
  if (grains.size() != std::size_t(s.grains.count))
    throw InvalidInput({{"initial_state", std::to_string(grains.size()) + " grains",
                         "grains.count = " + std::to_string(s.grains.count) + " grains"}});
  double r_max = 0.0;
  for (std::size_t i = 0; i < grains.size() && errors.size() < kMaxReported; ++i) {
    const GrainInit& g = grains[i];
    const bool finite = std::isfinite(g.x) && std::isfinite(g.y) && std::isfinite(g.radius) &&
                        std::isfinite(g.vx) && std::isfinite(g.vy) && std::isfinite(g.w);
    if (!finite)
      errors.push_back({at(i), describe(g), "finite position, radius and velocities"});
    else if (!(g.radius > 0.0))
      errors.push_back({at(i), describe(g), "radius > 0 m"});
    else if (s.bottom.kind != BottomKind::none && g.y < 0.0)
      errors.push_back({at(i), describe(g), "a centre above the bottom (y >= 0 m)"});
    else
      r_max = std::max(r_max, g.radius);
  }
  if (!errors.empty()) throw InvalidInput(std::move(errors));

  // The engine's own candidate search, without a skin: every pair and bottom contact within reach.
  GrainState state;
  state.resize(grains.size());
  for (std::size_t i = 0; i < grains.size(); ++i) {
    state.x[i] = grains[i].x;
    state.y[i] = grains[i].y;
    state.radius[i] = grains[i].radius;
  }
  const double L = s.channel.length;
  NeighborList list;
  // As derive_run_parameters: the glued spheres tile the channel exactly.
  const double spacing = s.bottom.kind == BottomKind::glued_row
                             ? s.channel.length / double(std::lround(L / s.bottom.diameter))
                             : 0.0;
  list.configure(s.channel.length, r_max, 0.0, {s.bottom.kind, 0.5 * s.bottom.diameter, spacing});
  list.build(state);
  const double limit = s.watchdog.max_overlap;
  auto allowed = [&](double r_small) {
    std::ostringstream o;
    o << "an overlap up to watchdog.max_overlap x the smaller radius = " << limit * r_small
      << " m (grains that overlap more are not pushed apart: give a state without them)";
    return o.str();
  };
  for (std::size_t k = 0; k < list.pair_count() && errors.size() < kMaxReported; ++k) {
    const std::uint32_t i = list.pair_i[k], j = list.pair_j[k];
    const double dx = state.x[i] - state.x[j] + list.pair_image[k] * L;
    const double dy = state.y[i] - state.y[j];
    const double overlap = state.radius[i] + state.radius[j] - std::hypot(dx, dy);
    const double r_small = std::min(state.radius[i], state.radius[j]);
    if (overlap > limit * r_small)
      errors.push_back({at(i),
                        "a grain overlapping initial_state[" + std::to_string(j) + "] by " +
                            metres(overlap),
                        allowed(r_small)});
  }
  for (std::size_t k = 0; k < list.bottom_pair_count() && errors.size() < kMaxReported; ++k) {
    const std::uint32_t i = list.bottom_i[k];
    const double rb = 0.5 * s.bottom.diameter;
    const double overlap = s.bottom.kind == BottomKind::flat
                               ? state.radius[i] - state.y[i]
                               : state.radius[i] + rb - std::hypot(state.x[i] - list.bottom_x[k],
                                                                   state.y[i]);
    const double r_small =
        s.bottom.kind == BottomKind::flat ? state.radius[i] : std::min(state.radius[i], rb);
    if (overlap > limit * r_small)
      errors.push_back({at(i),
                        "a grain overlapping the bottom" +
                            (s.bottom.kind == BottomKind::flat
                                 ? std::string()
                                 : " (the glued sphere at x = " + metres(list.bottom_x[k]) + ")") +
                            " by " + metres(overlap),
                        allowed(r_small)});
  }
  if (!errors.empty()) throw InvalidInput(std::move(errors));
}

}  // namespace granlab
