# granlab-sim: the engine as a standalone program (debugging, benchmarks, the Slurm worker).
# (A fuzzing build, GRANLAB_FUZZ, takes only the libraries below.)
# Each folder is a library with its own include root (granlab_include_root): it sees the
# folders of what it links and no others (docs/ARCHITECTURE.md, "Layers").
find_package(spdlog REQUIRED)

# The spool: what granlabd's spool executors (Slurm) and granlab-sim on a node exchange.
add_library(granlab_spool STATIC spool/run_spool.cpp)
granlab_include_root(granlab_spool spool)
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
  granlab_include_root(granlab-sim sim)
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
# granlabd in layers, each depending only on those below it:
#   config     the config file's conventions shared by the settings of every layer (header only)
#   store      the database and its tables, the job and run records
#   executor   the executor interface and the spool protocol's host (header only)
#   pool       the local executor: worker threads      -> executor
#   slurm      the Slurm executor                      -> executor, store, spool
#   jobs       planning, recording, deciding           -> store, executor (not pool, not slurm)
#   http       the API's handler (no sockets)          -> jobs
#   granlabd_core: the configuration (which executor) and the token file, over all of them.
add_library(granlabd_config INTERFACE)
granlab_include_root(granlabd_config INTERFACE daemon/config)

add_library(granlabd_store STATIC
  daemon/store/job_types.cpp
  daemon/store/utc_time.cpp
  daemon/store/database.cpp
  daemon/store/schema.cpp
  daemon/store/database_backup.cpp
  daemon/store/sample_pruning.cpp
  daemon/store/audit_log.cpp
  daemon/store/job_store.cpp
  daemon/store/job_store_queries.cpp
  daemon/store/job_rows.cpp
  daemon/store/job_changes.cpp
  daemon/store/series_store.cpp
  daemon/store/settled_layer_store.cpp
  daemon/store/checkpoint_store.cpp
  daemon/store/slurm_run_store.cpp
  daemon/store/frame_store.cpp)
granlab_include_root(granlabd_store daemon/store)
target_link_libraries(granlabd_store PUBLIC granlab_engine granlab_snapshot SQLiteCpp
  SQLite::SQLite3 spdlog::spdlog Threads::Threads PRIVATE granlab_flags)

add_library(granlabd_executor INTERFACE)
granlab_include_root(granlabd_executor INTERFACE daemon/executor)
target_link_libraries(granlabd_executor INTERFACE granlab_spool)

add_library(granlabd_pool STATIC daemon/pool/run_pool.cpp)
granlab_include_root(granlabd_pool daemon/pool)
target_link_libraries(granlabd_pool PUBLIC granlabd_executor Threads::Threads PRIVATE granlab_flags)

add_library(granlabd_slurm STATIC
  daemon/slurm/command_runner.cpp
  daemon/slurm/slurm_states.cpp
  daemon/slurm/slurm_executor.cpp
  daemon/slurm/slurm_options.cpp)
granlab_include_root(granlabd_slurm daemon/slurm)
target_link_libraries(granlabd_slurm PUBLIC granlabd_executor granlabd_store granlab_spool
  granlabd_config spdlog::spdlog PRIVATE granlab_flags)

add_library(granlabd_jobs STATIC
  daemon/jobs/job_limits.cpp
  daemon/jobs/job_request.cpp
  daemon/jobs/job_analysis.cpp
  daemon/jobs/fc_search_plan.cpp
  daemon/jobs/settle_once.cpp
  daemon/jobs/storage_watch.cpp
  daemon/jobs/job_service.cpp
  daemon/jobs/job_service_run.cpp
  daemon/jobs/run_outcome.cpp
  daemon/jobs/job_service_spool.cpp)
granlab_include_root(granlabd_jobs daemon/jobs)
target_link_libraries(granlabd_jobs PUBLIC granlabd_store granlabd_executor granlabd_config
  granlab_analysis spdlog::spdlog PRIVATE granlab_flags)

add_library(granlabd_api STATIC
  daemon/http/request_target.cpp
  daemon/http/problem_response.cpp
  daemon/http/api_handler.cpp
  daemon/http/api_routes.cpp
  daemon/http/api_audit.cpp
  daemon/http/json_response.cpp
  daemon/http/run_series_response.cpp
  daemon/http/run_frames_response.cpp
  daemon/http/backup_response.cpp
  daemon/http/token_file.cpp
  daemon/http/access_list.cpp
  daemon/http/metrics_text.cpp
  daemon/http/web_assets.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cpp)
granlab_include_root(granlabd_api daemon/http)
target_link_libraries(granlabd_api PUBLIC granlabd_jobs PRIVATE granlab_flags)

# The top: which executor (daemon_config), the token file; what granlabd and its tests link.
add_library(granlabd_core STATIC daemon/daemon_config.cpp)
target_include_directories(granlabd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/daemon)
target_link_libraries(granlabd_core PUBLIC granlabd_api granlabd_pool granlabd_slurm
  PRIVATE granlab_flags)
granlab_unity_build(granlabd_store granlabd_slurm granlabd_jobs granlabd_api)

# The Beast server on its own: the two TUs that include Beast (the socket server, and the
# raw-bytes entry of the HTTP fuzzer), compiled once for granlabd and the tests.
add_library(granlabd_http STATIC daemon/http/http_server.cpp daemon/http/raw_request.cpp)
target_link_libraries(granlabd_http PUBLIC granlabd_core PRIVATE Boost::headers granlab_flags)

if(NOT GRANLAB_FUZZ)
  add_executable(granlabd daemon/granlabd_main.cpp)
  target_link_libraries(granlabd PRIVATE granlabd_http CLI11::CLI11 granlab_flags)
  target_compile_definitions(granlabd PRIVATE GRANLAB_VERSION="${PROJECT_VERSION}")
endif()
