// Turns run-time booleans into compile-time constants, so one call site selects among the
// template instances of a kernel: with_flag(b, [](auto on) { use<decltype(on)::value>(); }).
#pragma once

#include <type_traits>

namespace granlab {

template <class F>
decltype(auto) with_flag(bool flag, F&& f) {
  if (flag) return f(std::true_type{});
  return f(std::false_type{});
}

}  // namespace granlab
