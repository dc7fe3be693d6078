// The instruction set the per-target engine code (the force kernels and the integrators) is
// compiled for, and the namespace that keeps each target's copy apart (docs/ARCHITECTURE.md,
// "One binary, the best path at run time"). CMake compiles those files once per target with
// GRANLAB_SIMD_TARGET_scalar, _avx2 or _avx512 (common/CMakeLists.txt); simd_path.cpp picks one
// when a Simulation is built.
//
// Two rules keep a target's instructions out of the others' code:
// - Its code lies in its own inline namespace (granlab::avx512::...), so no function of it
//   shares a name, and so a linker's copy, with another target's.
// - The target is switched on by `#pragma GCC target` (GRANLAB_SIMD_BEGIN), not by -m flags,
//   and only after every shared header is included (engine/simd_kernel_prelude.hpp): a function
//   takes the target of the place it is defined in, so the std library's and the shared engine
//   headers' out-of-line copies stay baseline x86-64; inlined into a target's code, they are
//   compiled for it. -ffp-contract=off holds inside the region: no fused multiply-add.
// A file including the per-target headers without a target (a test, a benchmark) gets them in
// granlab::own_flags, compiled with that file's flags.
#pragma once

#if defined(GRANLAB_SIMD_TARGET_avx512)
#define GRANLAB_SIMD_NS avx512
#define GRANLAB_SIMD_WIDE 1
// _Pragma takes one string literal, not a concatenation:
// clang-format off
#define GRANLAB_SIMD_PRAGMA _Pragma("GCC target(\"avx512f,avx512vl,avx512dq,avx512bw,avx512cd,avx2,bmi,bmi2,lzcnt,popcnt\")")
// clang-format on
#elif defined(GRANLAB_SIMD_TARGET_avx2)
#define GRANLAB_SIMD_NS avx2
#define GRANLAB_SIMD_WIDE 0
#define GRANLAB_SIMD_PRAGMA _Pragma("GCC target(\"avx2,bmi,bmi2,lzcnt,popcnt\")")
#elif defined(GRANLAB_SIMD_TARGET_scalar)
#define GRANLAB_SIMD_NS scalar
#define GRANLAB_SIMD_WIDE 0
#define GRANLAB_SIMD_PRAGMA
#else
#define GRANLAB_SIMD_NS own_flags
#ifdef __AVX512F__
#define GRANLAB_SIMD_WIDE 1
#else
#define GRANLAB_SIMD_WIDE 0
#endif
#define GRANLAB_SIMD_PRAGMA
#endif

// The small vector helpers of a pass, inlined whatever GCC's size limits say: out of line they
// pass their vectors through memory, and GCC decides differently under each -mtune.
#define GRANLAB_SIMD_INLINE [[gnu::always_inline]] inline

// Around the per-target includes and definitions of a per-target file.
#define GRANLAB_SIMD_BEGIN _Pragma("GCC push_options") GRANLAB_SIMD_PRAGMA
#define GRANLAB_SIMD_END _Pragma("GCC pop_options")

// Inside namespace granlab, around each per-target header's contents.
#define GRANLAB_SIMD_NAMESPACE_BEGIN inline namespace GRANLAB_SIMD_NS {
#define GRANLAB_SIMD_NAMESPACE_END }
