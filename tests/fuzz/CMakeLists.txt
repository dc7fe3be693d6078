# Two fuzzers, each one property: the scene's (scene_fuzz_check.hpp) and granlabd's HTTP
# request handling (http_fuzz_check.hpp). Each is replayed over its kept corpus in every
# build; the libFuzzer targets themselves are built when configured with clang and
# GRANLAB_FUZZ=ON (tests/fuzz/run_fuzz.sh).
add_library(granlab_scene_fuzz_check STATIC scene_fuzz_check.cpp)
target_link_libraries(granlab_scene_fuzz_check PUBLIC granlab_engine granlab_flags)

add_library(granlab_http_fuzz_check STATIC http_fuzz_check.cpp)
target_link_libraries(granlab_http_fuzz_check PUBLIC granlabd_http granlab_flags)

if(GRANLAB_FUZZ)
  add_executable(granlab_scene_fuzzer scene_fuzz_target.cpp)
  target_link_libraries(granlab_scene_fuzzer PRIVATE granlab_scene_fuzz_check)
  target_link_options(granlab_scene_fuzzer PRIVATE -fsanitize=fuzzer)
  add_executable(granlab_http_fuzzer http_fuzz_target.cpp)
  target_link_libraries(granlab_http_fuzzer PRIVATE granlab_http_fuzz_check)
  target_link_options(granlab_http_fuzzer PRIVATE -fsanitize=fuzzer)
else()
  add_executable(scene_fuzz_replay scene_fuzz_replay.cpp)
  target_link_libraries(scene_fuzz_replay PRIVATE granlab_scene_fuzz_check)
  add_test(NAME scene_fuzz_corpus
    COMMAND scene_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
  add_executable(http_fuzz_replay http_fuzz_replay.cpp)
  target_link_libraries(http_fuzz_replay PRIVATE granlab_http_fuzz_check)
  add_test(NAME http_fuzz_corpus
    COMMAND http_fuzz_replay ${CMAKE_SOURCE_DIR}/tests/data/http_corpus
            ${CMAKE_CURRENT_SOURCE_DIR}/http_corpus)
endif()
