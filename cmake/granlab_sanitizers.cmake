# Instrumented builds, on the shared granlab_flags so that every target gets the same.
#   GRANLAB_SANITIZE=ON  AddressSanitizer + UndefinedBehaviorSanitizer (deploy/test.sh runs the
#                        suite once this way; any report fails the test that triggered it)
#   GRANLAB_FUZZ=ON      clang only: coverage for libFuzzer on the scene code (tests/fuzz)
option(GRANLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRANLAB_FUZZ "Build only the scene library and its libFuzzer target (clang)" OFF)

set(granlab_sanitizers "")
if(GRANLAB_SANITIZE OR GRANLAB_FUZZ)
  set(granlab_sanitizers address,undefined)
endif()
if(granlab_sanitizers)
  target_compile_options(granlab_flags INTERFACE -fsanitize=${granlab_sanitizers}
    -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(granlab_flags INTERFACE -fsanitize=${granlab_sanitizers})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 under ASan reports Boost.Beast's optionals as maybe-uninitialized (false positives).
    target_compile_options(granlab_flags INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()
if(GRANLAB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRANLAB_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  target_compile_options(granlab_flags INTERFACE -fsanitize=fuzzer-no-link)
endif()
