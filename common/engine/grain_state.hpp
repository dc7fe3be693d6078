// The mobile grains, structure of arrays, in the container's frame (the bottom is at rest
// there; the drive is the inertial body force -m X''(t)). Positions are unwrapped between
// neighbour-list builds; NeighborList::build wraps x into [0, L).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace granlab {

struct GrainState {
  std::vector<double> x, y;     // centre, m
  std::vector<double> vx, vy;   // velocity, m/s
  std::vector<double> w;        // angular velocity about z, rad/s (counter-clockwise)
  std::vector<double> fx, fy;   // contact force of the current step, N
  std::vector<double> torque;   // contact torque of the current step, N m
  std::vector<double> radius, mass, inv_mass, inv_inertia;
  // 1 where the force kernel added a contact this step (the force may still be zero): Verlet
  // reads the forces, spins and masses of flagged 8-grain chunks only.
  std::vector<std::uint8_t> pushed;

  std::size_t size() const { return x.size(); }

  void resize(std::size_t n) {
    for (auto* v :
         {&x, &y, &vx, &vy, &w, &fx, &fy, &torque, &radius, &mass, &inv_mass, &inv_inertia})
      v->assign(n, 0.0);
    pushed.assign(n, 0);
  }
};

}  // namespace granlab
