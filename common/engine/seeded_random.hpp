// A generator whose stream is fixed by the C++ standard (mt19937_64) and a conversion to
// doubles written here, so a seed gives the same grains with every compiler and library
// (std::uniform_real_distribution is implementation-defined).
#pragma once

#include <cstdint>
#include <random>

namespace granlab {

class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1), 53 random bits.
  double uniform() { return double(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace granlab
