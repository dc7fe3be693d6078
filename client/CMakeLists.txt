# granlab: the command-line client.
add_executable(granlab granlab_main.cpp scene_commands.cpp presets_command.cpp analyze_commands.cpp
  job_commands.cpp result_commands.cpp server_commands.cpp plot_command.cpp job_follow.cpp quantity_text.cpp daemon_client.cpp
  set_assignment.cpp study_plan.cpp study_driver.cpp study_results.cpp study_slow_hysteresis.cpp study_cost.cpp study_report.cpp
  paper_window_comparison.cpp frames_command.cpp
  study_figures.cpp reproduce_command.cpp external_tool.cpp run_frames_fetch.cpp movie_command.cpp plot_run.cpp)
target_link_libraries(granlab PRIVATE granlab_analysis granlab_snapshot granlab_api CLI11::CLI11 Boost::headers Threads::Threads
  granlab_flags)
target_compile_definitions(granlab PRIVATE GRANLAB_VERSION="${PROJECT_VERSION}")
granlab_unity_build(granlab)
