#include "engine/simd_factories.hpp"

namespace granlab {

std::unique_ptr<Integrator> make_integrator(const EffectSet& e, double dt, std::size_t n,
                                            bool long_layer, bool free_flights, SimdPath path) {
  switch (path) {
#ifdef GRANLAB_SIMD_HAVE_avx512
    case SimdPath::avx512:
      return avx512::make_target_integrator(e, dt, n, long_layer, free_flights);
#endif
#ifdef GRANLAB_SIMD_HAVE_avx2
    case SimdPath::avx2:
      return avx2::make_target_integrator(e, dt, n, long_layer, free_flights);
#endif
    default:
      return scalar::make_target_integrator(e, dt, n, long_layer, free_flights);
  }
}

}  // namespace granlab
