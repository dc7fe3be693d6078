// linear_pairs_avx512.hpp's passes as the engine's avx512 copy compiles them (simd_target.hpp),
// for tests/wide_contact_lanes_test.cpp, which is compiled for any x86-64: its checks call
// these only where cpu_runs(SimdPath::avx512), whatever flags the build has.
#pragma once

#include <cstddef>
#include <cstdint>

#include "engine/linear_pairs_records.hpp"

namespace granlab::lanes_avx512 {

double pair_terms(bool clip, const lanes::Operand* g, const lanes::PairInputs& in, std::size_t real,
                  std::size_t padded, double excess, const lanes::LinearConstants& k,
                  lanes::PairTerms* out);
void add_pair_terms(const lanes::PairTerms* t, const std::uint32_t* i, const std::uint32_t* j,
                    std::size_t m, lanes::SumRecord* sums, std::uint8_t* pushed);
double wall_terms(bool clip, const lanes::Operand* g, const std::uint32_t* index,
                  const double* gamma_n, const double* dx, const double* dy, const double* d2,
                  std::size_t real, std::size_t padded, double excess,
                  const lanes::WallConstants& k, lanes::PairTerms* out);
void add_wall_terms(const lanes::PairTerms* t, const std::uint32_t* index, std::size_t m,
                    lanes::SumRecord* sums, std::uint8_t* pushed);

}  // namespace granlab::lanes_avx512
