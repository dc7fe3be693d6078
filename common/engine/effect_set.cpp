#include "engine/effect_set.hpp"

namespace granlab {

EffectSet effects_for(const Scene& s) {
  EffectSet e;
  e.bottom = s.bottom.kind;
  e.friction_grain = s.friction.mu > 0.0;
  e.friction_bottom = s.friction.mu_wall > 0.0 && s.bottom.kind != BottomKind::none;
  e.rotation = s.rotation.enabled && (e.friction_grain || e.friction_bottom);
  e.gravity = s.gravity.g > 0.0;
  e.normal_clipping = s.contact.clip_normal;
  e.drive = s.drive.kind;
  e.law = s.contact.law;
  e.damping = s.contact.damping;
  e.integrator = s.integrator.kind;
  if (e.friction_grain || e.friction_bottom) e.tangential = s.friction.model;
  return e;
}

std::string kernel_name(const EffectSet& e) {
  std::string k = std::string(to_string(e.law)) + "/" + to_string(e.damping);
  if (e.friction_grain || e.friction_bottom) {
    k += e.tangential == TangentialModel::spring ? "+spring(" : "+friction(";
    k += e.friction_grain ? (e.friction_bottom ? "grain,bottom" : "grain") : "bottom";
    k += ")";
  }
  if (e.rotation) k += "+rotation";
  if (e.normal_clipping) k += "+clipping";
  k += std::string("+bottom:") + to_string(e.bottom);
  if (e.gravity) k += "+gravity";
  if (e.drive != DriveKind::none) k += std::string("+drive:") + to_string(e.drive);
  k += std::string("+") + to_string(e.integrator);
  return k;
}

}  // namespace granlab
