# Unity builds for the layers around the engine: their translation units compiled in batches,
# so the headers they share (nlohmann/json, spdlog, GoogleTest, CLI11) are parsed and their
# templates instantiated once per batch instead of once per file. deploy/test.sh and
# deploy/quickstart.sh turn it on (a clean build is what they do); left off, an edit
# recompiles one file instead of its batch. The engine is never batched: its kernels are the
# product, compiled one effect set per file.
option(GRANLAB_UNITY "Compile scene, analysis, daemon, client and test targets in batches" OFF)

function(granlab_unity_build)
  if(GRANLAB_UNITY)
    set_target_properties(${ARGN} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()
