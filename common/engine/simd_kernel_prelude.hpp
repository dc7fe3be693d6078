// Every header the per-target code (simd_target.hpp) includes that is not itself per-target,
// included before a per-target file opens its region: defined outside the region, their
// functions keep baseline x86-64 code wherever the linker takes them from. A header added to
// the per-target code's includes belongs here too (tests/simd_objects_check.py finds what
// was missed: vector instructions in a function without a target namespace).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

// GCC 12's AVX-512 headers warn of the uninitialised operand they pass on purpose
// (_mm512_undefined_pd, GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

#include "engine/compile_time_switch.hpp"
#include "engine/contact_candidates.hpp"
#include "engine/contact_law_hertz.hpp"
#include "engine/contact_law_linear.hpp"
#include "engine/effect_set.hpp"
#include "engine/force_kernel.hpp"
#include "engine/grain_state.hpp"
#include "engine/integrator.hpp"
#include "engine/linear_pairs_records.hpp"
#include "engine/simd_target.hpp"
#include "engine/spring_slots.hpp"
#include "engine/tangential_spring.hpp"
#include "engine/tangential_viscous.hpp"
