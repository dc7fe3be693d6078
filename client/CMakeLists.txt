# granlab: the command-line client.
add_executable(granlab granlab_main.cpp scene_commands.cpp analyze_commands.cpp)
target_link_libraries(granlab PRIVATE granlab_common CLI11::CLI11 granlab_flags)
target_compile_definitions(granlab PRIVATE GRANLAB_VERSION="${PROJECT_VERSION}")
