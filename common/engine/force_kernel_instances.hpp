// Instantiates ContactForceKernel for every valid effect combination with one bottom kind.
// Included by the three force_kernel_bottom_*.cpp files only (split to compile in parallel).
#pragma once

#include "engine/simd_target.hpp"

#include "engine/compile_time_switch.hpp"
#include "engine/contact_force_kernel.hpp"
#include "engine/contact_law_hertz.hpp"
#include "engine/contact_law_linear.hpp"
#include "engine/tangential_spring.hpp"
#include "engine/tangential_viscous.hpp"

namespace granlab {
GRANLAB_SIMD_NAMESPACE_BEGIN

template <BottomKind Bottom>
std::unique_ptr<ForceKernel> make_force_kernel_for(const EffectSet& e, const Scene& scene,
                                                   const RunParameters& run);

template <BottomKind Bottom, class Law, class Tangential>
std::unique_ptr<ForceKernel> make_with_laws(const EffectSet& e, const Scene& scene,
                                            const RunParameters& run) {
  const ForceParams p = force_params_for(scene, run);
  const typename Law::Params law = Law::Params::from_scene(scene, run);
  const typename Tangential::Params tan = Tangential::Params::from_scene(scene, run);
  return with_flag(e.normal_clipping, [&](auto clip) {
    return with_flag(e.friction_grain, [&](auto fg) {
      return with_flag(e.friction_bottom, [&](auto fb) {
        return with_flag(e.rotation, [&](auto rot) -> std::unique_ptr<ForceKernel> {
          constexpr bool kFg = decltype(fg)::value, kFb = decltype(fb)::value,
                         kRot = decltype(rot)::value, kClip = decltype(clip)::value;
          // Rotation without any tangential force, bottom friction without a bottom, or a
          // tangential spring without friction, is never requested (effects_for) and so never
          // compiled.
          if constexpr ((kRot && !kFg && !kFb) || (kFb && Bottom == BottomKind::none) ||
                        (Tangential::kHistory && !kFg && !kFb)) {
            return nullptr;
          } else {
            return std::make_unique<
                ContactForceKernel<Law, Tangential, kFg, kFb, kRot, Bottom, kClip>>(p, law, tan);
          }
        });
      });
    });
  });
}

// The tangential law beside the normal one: EffectSet::tangential.
template <BottomKind Bottom, class Law>
std::unique_ptr<ForceKernel> make_with_law(const EffectSet& e, const Scene& scene,
                                           const RunParameters& run) {
  if (e.tangential == TangentialModel::spring)
    return make_with_laws<Bottom, Law, SpringFriction<Law::kConstantStiffness>>(e, scene, run);
  return make_with_laws<Bottom, Law, ViscousFriction>(e, scene, run);
}

// One line per law (and damping model): the dispatch reads EffectSet::law.
#define GRANLAB_FORCE_KERNELS_FOR(BOTTOM)                                                        \
  template <>                                                                                    \
  std::unique_ptr<ForceKernel> make_force_kernel_for<BOTTOM>(                                    \
      const EffectSet& e, const Scene& scene, const RunParameters& run) {                        \
    if (e.law == ContactLawKind::hertz) return make_with_law<BOTTOM, HertzTsuji>(e, scene, run); \
    if (e.damping == DampingModel::per_pair)                                                     \
      return make_with_law<BOTTOM, LinearSpringDashpot<PerPairDamping>>(e, scene, run);          \
    return make_with_law<BOTTOM, LinearSpringDashpot<MeanPairDamping>>(e, scene, run);           \
  }

GRANLAB_SIMD_NAMESPACE_END
}  // namespace granlab
