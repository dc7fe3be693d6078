// The physical effects a scene calls for. The engine compiles one force kernel and one
// integrator per combination (force_kernel_dispatch.cpp), so an effect that is off costs
// nothing: no code for it runs and no state for it is kept.
#pragma once

#include <string>

#include "scene/scene.hpp"

namespace granlab {

struct EffectSet {
  bool friction_grain = true;   // tangential force between grains
  bool friction_bottom = true;  // tangential force against the bottom
  bool rotation = true;         // grains spin (needs a tangential force to matter)
  bool gravity = true;
  bool normal_clipping = false;  // F_n >= 0
  DriveKind drive = DriveKind::horizontal;
  BottomKind bottom = BottomKind::glued_row;
  ContactLawKind law = ContactLawKind::linear;
  DampingModel damping = DampingModel::per_pair;
  // The tangential law where there is friction (viscous when there is none: nothing to keep).
  TangentialModel tangential = TangentialModel::viscous;
  IntegratorKind integrator = IntegratorKind::gear5;

  bool body_force() const { return gravity || drive != DriveKind::none; }
  bool operator==(const EffectSet&) const = default;
};

// The smallest set that simulates the scene: a coefficient of zero turns its effect off
// (mu = 0: no friction kernel; no friction anywhere: no rotation, no tangential springs).
EffectSet effects_for(const Scene& scene);

// A short name of the compiled kernel; the ristow1997 scene's is
// linear/per_pair+friction(grain,bottom)+rotation+bottom:glued_row+gravity+drive:horizontal+gear5
std::string kernel_name(const EffectSet& effects);

}  // namespace granlab
