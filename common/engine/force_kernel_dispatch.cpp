#include <stdexcept>

#include "engine/simd_factories.hpp"

namespace granlab {

ForceParams force_params_for(const Scene& scene, const RunParameters& run) {
  ForceParams p;
  p.mu = scene.friction.mu;
  p.mu_wall = scene.friction.mu_wall;
  p.gamma_s = run.gamma_s;
  p.bottom_radius = scene.bottom.kind == BottomKind::glued_row ? 0.5 * scene.bottom.diameter : 0.0;
  p.overlap_limit = scene.watchdog.max_overlap;
  return p;
}

namespace {

// One target's kernel for the scene's bottom.
template <
    std::unique_ptr<ForceKernel> (*Glued)(const EffectSet&, const Scene&, const RunParameters&),
    std::unique_ptr<ForceKernel> (*Flat)(const EffectSet&, const Scene&, const RunParameters&),
    std::unique_ptr<ForceKernel> (*None)(const EffectSet&, const Scene&, const RunParameters&)>
std::unique_ptr<ForceKernel> for_bottom(const EffectSet& e, const Scene& scene,
                                        const RunParameters& run) {
  switch (e.bottom) {
    case BottomKind::glued_row:
      return Glued(e, scene, run);
    case BottomKind::flat:
      return Flat(e, scene, run);
    case BottomKind::none:
      return None(e, scene, run);
  }
  return nullptr;
}

#define GRANLAB_TARGET_KERNELS(NS)                             \
  for_bottom<NS::make_force_kernel_for<BottomKind::glued_row>, \
             NS::make_force_kernel_for<BottomKind::flat>,      \
             NS::make_force_kernel_for<BottomKind::none>>

}  // namespace

std::unique_ptr<ForceKernel> make_force_kernel(const EffectSet& e, const Scene& scene,
                                               const RunParameters& run, SimdPath path) {
  std::unique_ptr<ForceKernel> k;
  switch (path) {
#ifdef GRANLAB_SIMD_HAVE_avx512
    case SimdPath::avx512:
      k = GRANLAB_TARGET_KERNELS(avx512)(e, scene, run);
      break;
#endif
#ifdef GRANLAB_SIMD_HAVE_avx2
    case SimdPath::avx2:
      k = GRANLAB_TARGET_KERNELS(avx2)(e, scene, run);
      break;
#endif
    default:
      k = GRANLAB_TARGET_KERNELS(scalar)(e, scene, run);
      break;
  }
  if (!k) throw std::invalid_argument("no force kernel for " + kernel_name(e) +
                                " (rotation needs friction; bottom friction needs a bottom)");
  return k;
}

}  // namespace granlab
