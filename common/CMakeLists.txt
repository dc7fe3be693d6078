# What the server and the client share, in three layers, each a library that sees only its own
# headers and those of the layers below it (docs/ARCHITECTURE.md, "Layers"):
#   granlab_scene    the scene: a plain value, its JSON, validation, canonical text and hash
#   granlab_engine   the DEM: derived parameters, kernels, integrators, a run, its results' JSON
#   granlab_analysis fits of the engine's results: f_c, exponents, scaling
#   granlab_snapshot particle frames as bytes (store, spool) and as ParaView/LAMMPS text
#   granlab_api      the API's replies as types, for the client
# No networking, no files, no database in any of them (the snapshot layer writes to streams).

# Each layer's include root links exactly its own source folder (granlab_include_root), so
# `#include "engine/..."` from the scene finds nothing and fails to build.

# The accuracy presets' measured figures, compiled in (written by bench/accuracy_report.py).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/scene/accuracy_figures.json GRANLAB_ACCURACY_FIGURES)
configure_file(scene/accuracy_figures.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/accuracy_figures.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS scene/accuracy_figures.json)
add_library(granlab_scene STATIC
  ${CMAKE_CURRENT_BINARY_DIR}/accuracy_figures.cpp
  scene/accuracy_presets.cpp
  scene/field_error.cpp
  scene/json_object_reader.cpp
  scene/json_bounded_parse.cpp
  scene/scene_presets.cpp
  scene/scene_json.cpp
  scene/scene_validate.cpp
  scene/scene_canonical.cpp
  scene/sha256.cpp
)
granlab_include_root(granlab_scene scene)
target_link_libraries(granlab_scene PUBLIC nlohmann_json::nlohmann_json granlab_flags)

add_library(granlab_engine STATIC
  engine/stability_bound.cpp
  engine/run_parameters.cpp
  engine/spring_parameters.cpp
  engine/feasible_scene.cpp
  engine/scene_hash.cpp
  engine/settle_key.cpp
  engine/dt_calibration.cpp
  engine/binary_collision.cpp
  engine/oblique_impact.cpp
  engine/effect_set.cpp
  engine/initial_packing.cpp
  engine/initial_state_check.cpp
  engine/neighbor_list.cpp
  engine/simd_path.cpp
  engine/force_kernel_dispatch.cpp
  engine/integrator_dispatch.cpp
  engine/simulation.cpp
  engine/simulation_sweep.cpp
  engine/snapshot.cpp
  engine/measurement.cpp
  engine/cycle_averages.cpp
  engine/watchdog.cpp
  engine/engine_run.cpp
  engine/resolved_scene.cpp
  engine/run_driver.cpp
  engine/drive_checkpoint.cpp
  engine/engine_json.cpp
)
granlab_include_root(granlab_engine engine)
target_link_libraries(granlab_engine PUBLIC granlab_scene PRIVATE Eigen3::Eigen)

# The force kernels and integrators once per instruction set, each copy in its own namespace
# (engine/simd_target.hpp); the engine picks one at run time (engine/simd_path.hpp). scalar is
# always compiled: every x86-64 runs it.
set(GRANLAB_SIMD_TARGETS "avx2;avx512" CACHE STRING
    "Vector copies of the engine's kernels besides scalar (avx2, avx512)")
set(GRANLAB_SIMD_TUNE "znver3" CACHE STRING
    "-mtune of the vector copies in a GRANLAB_NATIVE=OFF build (empty: the compiler's generic)")
foreach(target scalar ${GRANLAB_SIMD_TARGETS})
  if(NOT target MATCHES "^(scalar|avx2|avx512)$")
    message(FATAL_ERROR "GRANLAB_SIMD_TARGETS: ${target} is not avx2 or avx512")
  endif()
  add_library(granlab_kernels_${target} OBJECT
    engine/force_kernel_bottom_glued_row.cpp
    engine/force_kernel_bottom_flat.cpp
    engine/force_kernel_bottom_none.cpp
    engine/integrator_instances.cpp)
  target_compile_definitions(granlab_kernels_${target} PRIVATE GRANLAB_SIMD_TARGET_${target})
  target_include_directories(granlab_kernels_${target} PRIVATE
    $<TARGET_PROPERTY:granlab_engine,INCLUDE_DIRECTORIES>)
  target_link_libraries(granlab_kernels_${target} PRIVATE granlab_scene granlab_flags)
  target_compile_options(granlab_kernels_${target} PRIVATE -fno-math-errno
    -O3 -fopenmp-simd)
  target_sources(granlab_engine PRIVATE $<TARGET_OBJECTS:granlab_kernels_${target}>)
  if(NOT target STREQUAL "scalar")
    target_compile_definitions(granlab_engine PUBLIC GRANLAB_SIMD_HAVE_${target})
    # Tuning (scheduling, alignment) changes no instruction set and no result. Generic tuning
    # cost the avx512 copy 5 % (Verlet) and 9 % (Gear) at rest on Zen 5 (docs/PERFORMANCE.md,
    # "The package build against the native one"); GCC 12 knows no Zen 4 or 5.
    if(NOT GRANLAB_NATIVE AND GRANLAB_SIMD_TUNE)
      target_compile_options(granlab_kernels_${target} PRIVATE -mtune=${GRANLAB_SIMD_TUNE})
    endif()
  endif()
endforeach()

add_library(granlab_analysis STATIC
  analysis/line_fit.cpp
  analysis/student_t.cpp
  analysis/frequency_series.cpp
  analysis/critical_frequency.cpp
  analysis/critical_exponent.cpp
  analysis/power_law_onset.cpp
  analysis/amplitude_scaling.cpp
  analysis/hysteresis.cpp
  analysis/relaxation.cpp
  analysis/weighted_mean.cpp
  analysis/next_frequency.cpp
  analysis/csv_table.cpp
  analysis/analysis_json.cpp
)
granlab_include_root(granlab_analysis analysis)
# Boost.Math (header-only) for the quantiles of the t and normal distributions.
target_link_libraries(granlab_analysis PUBLIC granlab_engine Eigen3::Eigen PRIVATE Boost::headers)

# The API's replies read into types (the client's side; docs/api.md is the contract).
add_library(granlab_api STATIC api/api_reply.cpp)
granlab_include_root(granlab_api api)
target_link_libraries(granlab_api PUBLIC granlab_engine PRIVATE granlab_flags)

add_library(granlab_snapshot STATIC snapshot/snapshot_files.cpp snapshot/snapshot_codec.cpp)
granlab_include_root(granlab_snapshot snapshot)
target_link_libraries(granlab_snapshot PUBLIC granlab_engine PRIVATE granlab_flags)
granlab_unity_build(granlab_scene granlab_analysis)

# The engine's loops are the product: full optimisation whatever the build type (the other
# layers too, as before the split, so their floating-point results do not depend on it).
# Under the sanitizers (deploy/test.sh's second pass) scene and analysis, which hold no hot
# loop, build at -O1: 40 % less compile time under ASan (line_fit.cpp 36 s -> 22 s), and with
# -ffp-contract=off the optimisation level changes no floating-point result.
foreach(layer scene engine analysis)
  if(GRANLAB_SANITIZE AND NOT layer STREQUAL "engine")
    target_compile_options(granlab_${layer} PRIVATE -O1)
  else()
    target_compile_options(granlab_${layer} PRIVATE -O3 -fopenmp-simd)
  endif()
endforeach()
# The engine never reads errno: without it a square root is one instruction, not a test of the
# argument and a call kept for errno on every contact. The same correctly rounded results.
target_compile_options(granlab_engine PRIVATE -fno-math-errno)
# GCC 12 reports a false -Wmaybe-uninitialized inside its own AVX-512 headers when Eigen's
# eigenvalue solver is vectorised; the warning is about the compiler's header, not our code.
set_source_files_properties(analysis/line_fit.cpp analysis/next_frequency.cpp
  PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
# The stability bounds: eigenvalues of constant 6x6 matrices, computed once per integrator and
# cached. Eigen's solver is the costliest compile of the project (42 s at -O3 -g, 99 s more
# under ASan on 2 cores); without debug info or instrumentation it is 21 s, and nothing in it
# touches memory a sanitizer would guard.
set_source_files_properties(engine/stability_bound.cpp PROPERTIES COMPILE_OPTIONS
  "-Wno-maybe-uninitialized;-g0;-fno-sanitize=all")
