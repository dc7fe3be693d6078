# granlab-sim: the engine as a standalone program (debugging, benchmarks, the Slurm worker).
add_executable(granlab-sim
  sim/granlab_sim_main.cpp
  sim/csv_series_sink.cpp
  sim/grain_state_csv.cpp)
target_link_libraries(granlab-sim PRIVATE granlab_common CLI11::CLI11 granlab_flags)
target_include_directories(granlab-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
