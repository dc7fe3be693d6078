# granlab-sim: the engine as a standalone program (debugging, benchmarks, the Slurm worker).
# (A fuzzing build, GRANLAB_FUZZ, takes only the libraries below.)
# The spool: what granlabd's Slurm executor and granlab-sim on a cluster node exchange.
add_library(granlab_spool STATIC spool/run_spool.cpp)
# Particle frames as files: ParaView .vtp/.pvd, LAMMPS dump text (and its reader).
add_library(granlab_snapshot STATIC snapshot/snapshot_files.cpp snapshot/snapshot_codec.cpp)
target_include_directories(granlab_snapshot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granlab_snapshot PUBLIC granlab_engine PRIVATE granlab_flags)
target_include_directories(granlab_spool PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granlab_spool PUBLIC granlab_engine nlohmann_json::nlohmann_json
  PRIVATE granlab_flags)

if(NOT GRANLAB_FUZZ)
  add_executable(granlab-sim
    sim/granlab_sim_main.cpp
    sim/spool_worker.cpp
    sim/snapshot_dir_writer.cpp
    sim/csv_series_sink.cpp
    sim/grain_state_csv.cpp)
  target_link_libraries(granlab-sim PRIVATE granlab_engine granlab_spool granlab_snapshot
    CLI11::CLI11 granlab_flags)
  target_include_directories(granlab-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()

# granlabd's parts as a library, so tests link the store, the job logic and the API handler
# without sockets. Beast is compiled in http_server.cpp only.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/daemon/http/openapi.json GRANLAB_OPENAPI_JSON)
configure_file(daemon/http/openapi_document.cpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS daemon/http/openapi.json)
# The dashboard's files, embedded at build time (an edit rebuilds granlabd, no reconfigure).
set(GRANLAB_WEB_FILES index.html dashboard.css dashboard.js api.js plot.js live_job.js
  queue_view.js job_view.js job_figures.js run_view.js snapshot_viewer.js favicon.svg)
list(TRANSFORM GRANLAB_WEB_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/daemon/web/
  OUTPUT_VARIABLE GRANLAB_WEB_PATHS)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cpp
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/daemon/web
    "-DFILES=${GRANLAB_WEB_FILES}" -DOUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cpp
    -P ${PROJECT_SOURCE_DIR}/cmake/embed_web_assets.cmake
  DEPENDS ${GRANLAB_WEB_PATHS} ${PROJECT_SOURCE_DIR}/cmake/embed_web_assets.cmake
  COMMENT "Embedding the dashboard (server/daemon/web)" VERBATIM)
find_package(SQLite3 REQUIRED)
find_package(SQLiteCpp REQUIRED)
find_package(spdlog REQUIRED)
add_library(granlabd_core STATIC
  daemon/daemon_config.cpp
  daemon/token_file.cpp
  daemon/store/database.cpp
  daemon/store/schema.cpp
  daemon/store/job_store.cpp
  daemon/store/job_store_queries.cpp
  daemon/store/job_rows.cpp
  daemon/store/job_changes.cpp
  daemon/store/series_store.cpp
  daemon/store/settled_layer_store.cpp
  daemon/store/checkpoint_store.cpp
  daemon/store/slurm_run_store.cpp
  daemon/store/frame_store.cpp
  daemon/jobs/job_types.cpp
  daemon/jobs/job_limits.cpp
  daemon/jobs/job_request.cpp
  daemon/jobs/job_analysis.cpp
  daemon/jobs/fc_search_plan.cpp
  daemon/jobs/run_pool.cpp
  daemon/jobs/settle_once.cpp
  daemon/jobs/storage_watch.cpp
  daemon/jobs/job_service.cpp
  daemon/jobs/job_service_run.cpp
  daemon/jobs/job_service_slurm.cpp
  daemon/slurm/command_runner.cpp
  daemon/slurm/slurm_states.cpp
  daemon/slurm/slurm_executor.cpp
  daemon/slurm/slurm_options.cpp
  daemon/http/request_target.cpp
  daemon/http/problem_response.cpp
  daemon/http/api_handler.cpp
  daemon/http/api_routes.cpp
  daemon/http/run_series_response.cpp
  daemon/http/run_frames_response.cpp
  daemon/http/metrics_text.cpp
  daemon/http/web_assets.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cpp)
target_include_directories(granlabd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/daemon)
target_link_libraries(granlabd_core PUBLIC granlab_analysis granlab_spool granlab_snapshot SQLiteCpp SQLite::SQLite3
  spdlog::spdlog Threads::Threads granlab_flags)
granlab_unity_build(granlabd_core)

# The Beast server on its own: the two TUs that include Beast (the socket server, and the
# raw-bytes entry of the HTTP fuzzer), compiled once for granlabd and the tests.
add_library(granlabd_http STATIC daemon/http/http_server.cpp daemon/http/raw_request.cpp)
target_link_libraries(granlabd_http PUBLIC granlabd_core PRIVATE Boost::headers granlab_flags)

if(NOT GRANLAB_FUZZ)
  add_executable(granlabd daemon/granlabd_main.cpp)
  target_link_libraries(granlabd PRIVATE granlabd_http CLI11::CLI11 granlab_flags)
  target_compile_definitions(granlabd PRIVATE GRANLAB_VERSION="${PROJECT_VERSION}")
endif()
