# Benchmarks: speed is shown here, not by timed tests. Figures go to docs/PERFORMANCE.md.
add_executable(effect_cost_bench effect_cost_bench.cpp)
target_link_libraries(effect_cost_bench PRIVATE granlab_engine benchmark::benchmark granlab_flags)

add_executable(contact_law_table contact_law_table.cpp)
target_link_libraries(contact_law_table PRIVATE granlab_engine granlab_flags)

add_executable(restitution_by_touch_phase restitution_by_touch_phase.cpp)
target_link_libraries(restitution_by_touch_phase PRIVATE granlab_engine granlab_flags)

add_executable(series_store_bench series_store_bench.cpp)
target_link_libraries(series_store_bench PRIVATE granlabd_core benchmark::benchmark granlab_flags)

find_package(Threads REQUIRED)
add_executable(paired_scaling paired_scaling.cpp)
target_link_libraries(paired_scaling PRIVATE granlab_engine Threads::Threads granlab_flags)

add_executable(cycle_phases cycle_phases.cpp)
target_link_libraries(cycle_phases PRIVATE granlab_engine granlab_flags)

add_executable(contact_loop_layout contact_loop_layout.cpp)
target_compile_options(contact_loop_layout PRIVATE -O3)
target_link_libraries(contact_loop_layout PRIVATE granlab_flags)

add_executable(contact_loop_colored contact_loop_colored.cpp)
target_compile_options(contact_loop_colored PRIVATE -O3)
target_link_libraries(contact_loop_colored PRIVATE granlab_flags)

add_executable(contact_loop_records contact_loop_records.cpp)
target_compile_options(contact_loop_records PRIVATE -O3)
target_link_libraries(contact_loop_records PRIVATE granlab_engine granlab_flags)  # its headers

add_executable(oblique_impacts oblique_impacts.cpp)
target_link_libraries(oblique_impacts PRIVATE granlab_engine granlab_flags)
