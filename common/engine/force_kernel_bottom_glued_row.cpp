#include "engine/force_kernel_instances.hpp"

namespace granlab {
GRANLAB_FORCE_KERNELS_FOR(BottomKind::glued_row)
}  // namespace granlab
