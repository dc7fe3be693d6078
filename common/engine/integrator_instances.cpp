// The integrators in one target's copy (compiled once per target: simd_target.hpp).
#include "engine/simd_kernel_prelude.hpp"

GRANLAB_SIMD_BEGIN
#include "engine/integrator_gear5.hpp"
#include "engine/integrator_verlet.hpp"

namespace granlab {
GRANLAB_SIMD_NAMESPACE_BEGIN

std::unique_ptr<Integrator> make_target_integrator(const EffectSet& e, double dt, std::size_t n,
                                                   bool long_layer, bool free_flights) {
  return with_flag(e.rotation, [&](auto rot) {
    return with_flag(e.body_force(), [&](auto body) -> std::unique_ptr<Integrator> {
      constexpr bool kRot = decltype(rot)::value, kBody = decltype(body)::value;
      if (e.integrator == IntegratorKind::gear5) return std::make_unique<Gear5<kRot, kBody>>(dt, n);
      return std::make_unique<VelocityVerlet<kRot, kBody>>(dt, long_layer, free_flights);
    });
  });
}

GRANLAB_SIMD_NAMESPACE_END
}  // namespace granlab
GRANLAB_SIMD_END
