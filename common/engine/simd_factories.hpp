// The factories each per-target copy provides (force_kernel_bottom_*.cpp and
// integrator_instances.cpp, compiled once per target: simd_target.hpp), declared for the
// dispatch that picks one (force_kernel_dispatch.cpp, integrator_dispatch.cpp), which sees
// none of their code.
#pragma once

#include <cstddef>
#include <memory>

#include "engine/force_kernel.hpp"
#include "engine/integrator.hpp"

#define GRANLAB_SIMD_FACTORIES(NS)                                                                 \
  namespace granlab::NS {                                                                          \
  template <BottomKind Bottom>                                                                     \
  std::unique_ptr<ForceKernel> make_force_kernel_for(const EffectSet& e, const Scene& scene,       \
                                                     const RunParameters& run);                    \
  std::unique_ptr<Integrator> make_target_integrator(const EffectSet& e, double dt, std::size_t n, \
                                                     bool long_layer, bool free_flights);          \
  }

GRANLAB_SIMD_FACTORIES(scalar)
#ifdef GRANLAB_SIMD_HAVE_avx2
GRANLAB_SIMD_FACTORIES(avx2)
#endif
#ifdef GRANLAB_SIMD_HAVE_avx512
GRANLAB_SIMD_FACTORIES(avx512)
#endif
