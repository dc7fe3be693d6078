// A number as text for error messages and reasons: shortest form at the given precision.
#pragma once

#include <sstream>
#include <string>

namespace granlab {

inline std::string number_text(double v, int precision = 4) {
  std::ostringstream o;
  o.precision(precision);
  o << v;
  return o.str();
}

}  // namespace granlab
