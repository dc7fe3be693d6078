#include <stdexcept>

#include "engine/force_kernel_instances.hpp"

namespace granlab {

std::unique_ptr<ForceKernel> make_force_kernel(const EffectSet& e, const ForceParams& p) {
  std::unique_ptr<ForceKernel> k;
  switch (e.bottom) {
    case BottomKind::glued_row: k = make_force_kernel_for<BottomKind::glued_row>(e, p); break;
    case BottomKind::flat: k = make_force_kernel_for<BottomKind::flat>(e, p); break;
    case BottomKind::none: k = make_force_kernel_for<BottomKind::none>(e, p); break;
  }
  if (!k) throw std::invalid_argument("no force kernel for " + kernel_name(e) +
                                " (rotation needs friction; bottom friction needs a bottom)");
  return k;
}

}  // namespace granlab
