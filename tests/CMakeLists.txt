include(GoogleTest)
add_subdirectory(fuzz)
add_executable(granlab_tests
  sha256_test.cpp
  scene_parse_test.cpp
  json_bounded_parse_test.cpp
  scene_canonical_test.cpp
  binary_collision_test.cpp
  hertz_collision_test.cpp
  energy_conservation_test.cpp
  motion_threshold_test.cpp
  periodic_wrap_test.cpp
  determinism_test.cpp
  two_step_sweep_test.cpp
  effect_kernel_test.cpp
  watchdog_test.cpp
  critical_frequency_test.cpp
  critical_exponent_test.cpp
  analysis_coverage_test.cpp
  amplitude_scaling_test.cpp
  student_t_test.cpp
  line_fit_test.cpp
  csv_table_test.cpp
  cycle_averages_test.cpp
  solid_stop_test.cpp
  converged_stop_test.cpp
  final_state_test.cpp
  settle_key_test.cpp
  settle_reuse_test.cpp
  drive_checkpoint_test.cpp
  enum_names_test.cpp
  snapshot_files_test.cpp
  wide_contact_lanes_test.cpp
  simd/wide_lanes_avx512.cpp
  tangential_spring_test.cpp
  relaxation_test.cpp
  weighted_mean_test.cpp
  resolved_scene_test.cpp
  run_driver_test.cpp
)
target_link_libraries(granlab_tests PRIVATE granlab_analysis granlab_snapshot GTest::gtest_main
  granlab_flags)
target_compile_definitions(granlab_tests PRIVATE GRANLAB_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_include_directories(granlab_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The avx512 copy of the wide passes, for the lane tests on any build (tests/simd/wide_lanes.hpp).
set_source_files_properties(simd/wide_lanes_avx512.cpp PROPERTIES
  COMPILE_DEFINITIONS GRANLAB_SIMD_TARGET_avx512 SKIP_UNITY_BUILD_INCLUSION ON)
# These define file-local helpers under the same names as a neighbour's (Outcome, Daemon, ...):
# compiled on their own in a unity build.
set_source_files_properties(converged_stop_test.cpp hard_cases/dissipation_test.cpp
  drive_checkpoint_test.cpp daemon/run_checkpoint_test.cpp resolved_scene_test.cpp
  run_driver_test.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
granlab_unity_build(granlab_tests)
gtest_discover_tests(granlab_tests DISCOVERY_TIMEOUT 60)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
include(${CMAKE_CURRENT_SOURCE_DIR}/python_checks.cmake)
granlab_python_checks(granlab_sim_cli cli/granlab_sim_cli_test.py)
granlab_python_checks(spool_worker cli/spool_worker_test.py)
granlab_python_checks(snapshot_cli cli/snapshot_cli_test.py)
granlab_python_checks(movie_cli cli/movie_cli_test.py TIMEOUT 300)
granlab_python_checks(granlab_analyze_cli cli/granlab_analyze_cli_test.py)
granlab_python_checks(granlab_presets_cli cli/granlab_presets_cli_test.py)
granlab_python_checks(search_breakdown cli/search_breakdown_test.py TIMEOUT 900)
granlab_python_checks(accuracy_study_only cli/accuracy_study_only_test.py TIMEOUT 900)
granlab_python_checks(window_compare cli/window_compare_test.py TIMEOUT 900)
granlab_python_checks(reproduce_cli cli/reproduce_cli_test.py TIMEOUT 900)
granlab_python_checks(paper_figures_data cli/paper_figures_data_test.py)
granlab_python_checks(python_client python/client_test.py TIMEOUT 600)
granlab_python_checks(python_install python/install_test.py TIMEOUT 300)
granlab_python_checks(python_openapi_fields python/openapi_fields_test.py)
granlab_python_checks(python_notebook python/notebook_test.py TIMEOUT 900)
# openapi.json through an external OpenAPI 3.0 validator, as client generators read it.
find_program(GRANLAB_NODE node REQUIRED)
add_test(NAME openapi_valid COMMAND ${GRANLAB_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/openapi/validate_openapi.js
         ${CMAKE_SOURCE_DIR}/server/daemon/http/openapi.json)

# The hard-case matrix (docs/stability.md): each case a named test asserting bounds.
add_executable(granlab_hard_case_tests
  hard_cases/stiffness_test.cpp
  hard_cases/dissipation_test.cpp
  hard_cases/friction_geometry_test.cpp
  hard_cases/drive_test.cpp
  hard_cases/long_run_test.cpp
  hard_cases/numbers_test.cpp)
target_include_directories(granlab_hard_case_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granlab_hard_case_tests PRIVATE granlab_analysis GTest::gtest_main granlab_flags)
granlab_unity_build(granlab_hard_case_tests)
gtest_discover_tests(granlab_hard_case_tests DISCOVERY_TIMEOUT 60)

# granlabd: store, worker pool, job logic and the API handler, without sockets.
add_executable(granlabd_tests
  daemon/job_store_test.cpp
  daemon/run_pool_test.cpp
  daemon/api_handler_test.cpp
  daemon/enum_names_test.cpp
  daemon/problem_response_test.cpp
  daemon/job_service_test.cpp
  daemon/run_outcome_test.cpp
  daemon/api_reply_test.cpp
  daemon/backup_restore_test.cpp
  daemon/sample_pruning_test.cpp
  daemon/named_users_test.cpp
  daemon/audit_log_test.cpp
  daemon/schema_fixtures_test.cpp
  daemon/fc_search_plan_test.cpp
  daemon/long_poll_test.cpp
  daemon/http_server_test.cpp
  daemon/settle_once_test.cpp
  daemon/run_checkpoint_test.cpp
  daemon/chained_sweep_test.cpp
  daemon/access_control_test.cpp
  daemon/slurm_states_test.cpp)
target_link_libraries(granlabd_tests PRIVATE granlabd_http granlab_api GTest::gtest_main granlab_flags)
target_compile_definitions(granlabd_tests
  PRIVATE GRANLAB_SCHEMA_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/daemon/schema_fixtures")
granlab_unity_build(granlabd_tests)
gtest_discover_tests(granlabd_tests DISCOVERY_TIMEOUT 60)
granlab_python_checks(granlab_daemon_cli cli/granlab_daemon_cli_test.py TIMEOUT 600)
add_test(NAME cli_reference
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_reference.py ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR}/docs/cli.md)
set_tests_properties(cli_reference PROPERTIES LABELS process)  # runs the built client
granlab_python_checks(client_examples cli/client_examples_test.py TIMEOUT 600)
granlab_python_checks(granlabd_integration integration/granlabd_integration_test.py TIMEOUT 600)
granlab_python_checks(frames_api integration/frames_api_test.py TIMEOUT 300)
granlab_python_checks(dashboard_browser integration/dashboard_browser_test.py TIMEOUT 600)
granlab_python_checks(deep_json integration/deep_json_test.py TIMEOUT 300)
granlab_python_checks(checkpoint_kill integration/checkpoint_kill_test.py TIMEOUT 600)
granlab_python_checks(kill_loop integration/kill_loop_test.py TIMEOUT 900)
granlab_python_checks(connection_limits integration/connection_limits_test.py TIMEOUT 300)
granlab_python_checks(hostile_requests integration/hostile_requests_test.py TIMEOUT 300)
granlab_python_checks(disk_full integration/disk_full_test.py TIMEOUT 300)
granlab_python_checks(load_mix integration/load_mix_test.py TIMEOUT 300)
# Against the real Slurm dev cluster (deploy/slurm-dev-cluster.sh, started by the tests).
granlab_python_checks(slurm_executor integration/slurm_executor_test.py TIMEOUT 900 LABELS slurm)
# The Debian package: built by CPack, installed with dpkg -i, served, removed (root).
granlab_python_checks(debian_package deploy/package_test.py TIMEOUT 600 LABELS package)

# Long physics checks: `ctest -L slow`, not in CI; results in docs/VALIDATION.md.
add_test(NAME fc_stiffness_check
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/physics/fc_stiffness_check.py ${CMAKE_BINARY_DIR})
set_tests_properties(fc_stiffness_check PROPERTIES LABELS slow TIMEOUT 21600)

# The layers of common/, server/ and client/: a wrong-way include must not build. Each layered
# target's include directories (its own root and those of what it links) are written at
# generation time for the check to compile against.
get_property(granlab_layered GLOBAL PROPERTY GRANLAB_LAYERED_TARGETS)
set(granlab_layer_dirs "")
foreach(t ${granlab_layered} granlab)
  get_target_property(type ${t} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(prop INTERFACE_INCLUDE_DIRECTORIES)
  else()
    set(prop INCLUDE_DIRECTORIES)
  endif()
  string(APPEND granlab_layer_dirs "${t}=$<TARGET_PROPERTY:${t},${prop}>\n")
endforeach()
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/layering/include_dirs.txt CONTENT "${granlab_layer_dirs}")
# One binary, the best path at run time (engine/simd_target.hpp): each vector copy keeps its
# instructions in its own namespace, and granlab-sim takes the right path, with the native
# run's bits, on CPUs without AVX-512 and without AVX2 (QEMU).
set(granlab_simd_objects)
foreach(target scalar ${GRANLAB_SIMD_TARGETS})
  list(APPEND granlab_simd_objects $<TARGET_OBJECTS:granlab_kernels_${target}>)
endforeach()
add_test(NAME simd_objects
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/simd/simd_objects_check.py
          ${CMAKE_OBJDUMP} ${granlab_simd_objects})
add_test(NAME simd_qemu
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/simd/qemu_cpu_test.py ${CMAKE_BINARY_DIR}
          ${GRANLAB_NATIVE})
set_tests_properties(simd_objects simd_qemu PROPERTIES LABELS process)
set_tests_properties(simd_qemu PROPERTIES SKIP_RETURN_CODE 77)

add_test(NAME layering
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers.py
          ${CMAKE_CXX_COMPILER} ${CMAKE_BINARY_DIR}/layering/include_dirs.txt)

# The suites' own code compiles at -O0: the code under test keeps its flags (the engine at
# -O3), and a test TU builds in 2/3 of the time (api_handler_test.cpp: 15.8 s at -O2 -g1,
# 10.0 s at -O0 -g1; 33 s at -O1 and 17 s at -O0 under the sanitizers).
foreach(suite granlab_tests granlab_hard_case_tests granlabd_tests)
  target_compile_options(${suite} PRIVATE -O0)
endforeach()
