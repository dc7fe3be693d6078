// The force kernels of one bottom kind, in one target's copy (compiled once per target:
// simd_target.hpp; the region and the prelude keep the copies apart).
#include "engine/simd_kernel_prelude.hpp"

GRANLAB_SIMD_BEGIN
#include "engine/force_kernel_instances.hpp"

namespace granlab {
GRANLAB_SIMD_NAMESPACE_BEGIN
GRANLAB_FORCE_KERNELS_FOR(BottomKind::flat)
GRANLAB_SIMD_NAMESPACE_END
}  // namespace granlab
GRANLAB_SIMD_END
