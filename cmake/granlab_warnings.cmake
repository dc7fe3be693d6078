# One place for the flags every granlab target gets.
add_library(granlab_flags INTERFACE)
target_compile_options(granlab_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion
  # Bitwise-reproducible results across CPUs: no fused multiply-add contraction, no -ffast-math.
  -ffp-contract=off)
if(GRANLAB_NATIVE)
  target_compile_options(granlab_flags INTERFACE -march=native)
endif()
