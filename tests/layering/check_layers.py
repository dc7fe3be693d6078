#!/usr/bin/env python3
"""The layers are enforced by the build: each library's include root holds only its own folder,
and a target sees the roots of what it links and no others (cmake/granlab_include_root.cmake,
docs/ARCHITECTURE.md "Layers"). This compiles one-line files against each target's include
directories and checks that an include the right way compiles and one the wrong way fails
because the header is not found (not for any other reason).

  check_layers.py CXX INCLUDE_DIRS_FILE   (lines TARGET=DIR;DIR;..., written by CMake)"""
import subprocess
import sys
import tempfile

cxx, dirs_file = sys.argv[1], sys.argv[2]
dirs = {}
for line in open(dirs_file):
    target, _, value = line.strip().partition("=")
    if target:
        dirs[target] = [d for d in value.split(";") if d]

# (target, header, may include it). Every layer: one header of its own, one below it that it
# uses, and the ones above or beside it that it must not see.
cases = [
    # common/: scene -> engine -> analysis, engine -> snapshot, engine -> api
    ("granlab_scene", "scene/scene.hpp", True),
    ("granlab_scene", "engine/run_parameters.hpp", False),
    ("granlab_scene", "analysis/line_fit.hpp", False),
    ("granlab_engine", "engine/engine_run.hpp", True),
    ("granlab_engine", "analysis/line_fit.hpp", False),
    ("granlab_engine", "snapshot/snapshot_codec.hpp", False),
    ("granlab_analysis", "analysis/line_fit.hpp", True),
    ("granlab_analysis", "snapshot/snapshot_codec.hpp", False),
    ("granlab_snapshot", "snapshot/snapshot_files.hpp", True),
    ("granlab_snapshot", "analysis/line_fit.hpp", False),
    # the API's replies as types: above the engine, beside analysis and snapshot
    ("granlab_api", "api/job_result.hpp", True),
    ("granlab_api", "engine/estimate.hpp", True),
    ("granlab_api", "analysis/line_fit.hpp", False),
    ("granlab_api", "snapshot/snapshot_codec.hpp", False),
    ("granlab_engine", "api/run_reply.hpp", False),
    # server/: the spool and granlab-sim know nothing of the daemon
    ("granlab_spool", "spool/run_spool.hpp", True),
    ("granlab_spool", "store/database.hpp", False),
    ("granlab-sim", "sim/spool_worker.hpp", True),
    ("granlab-sim", "spool/run_spool.hpp", True),
    ("granlab-sim", "store/database.hpp", False),
    ("granlab-sim", "jobs/job_service.hpp", False),
    # the daemon: store <- executor <- {pool, slurm}; store, executor <- jobs <- http
    ("granlabd_store", "store/job_store.hpp", True),
    ("granlabd_store", "jobs/job_service.hpp", False),
    ("granlabd_store", "executor/run_executor.hpp", False),
    ("granlabd_store", "http/api_handler.hpp", False),
    ("granlabd_executor", "executor/spool_run_host.hpp", True),
    ("granlabd_executor", "store/job_store.hpp", False),
    ("granlabd_executor", "jobs/job_service.hpp", False),
    ("granlabd_pool", "pool/run_pool.hpp", True),
    ("granlabd_pool", "store/job_store.hpp", False),
    ("granlabd_pool", "jobs/job_service.hpp", False),
    ("granlabd_pool", "slurm/slurm_executor.hpp", False),
    ("granlabd_slurm", "slurm/slurm_executor.hpp", True),
    ("granlabd_slurm", "store/slurm_run_store.hpp", True),
    ("granlabd_slurm", "jobs/job_service.hpp", False),
    ("granlabd_slurm", "pool/run_pool.hpp", False),
    ("granlabd_jobs", "jobs/job_service.hpp", True),
    ("granlabd_jobs", "store/job_store.hpp", True),
    ("granlabd_jobs", "pool/run_pool.hpp", False),
    ("granlabd_jobs", "slurm/slurm_executor.hpp", False),
    ("granlabd_jobs", "http/api_handler.hpp", False),
    ("granlabd_api", "http/api_handler.hpp", True),
    ("granlabd_api", "pool/run_pool.hpp", False),
    ("granlabd_api", "slurm/slurm_executor.hpp", False),
    ("granlabd_api", "daemon_config.hpp", False),
    # client/: common/ only
    ("granlab", "analysis/line_fit.hpp", True),
    ("granlab", "api/run_reply.hpp", True),
    ("granlab", "snapshot/snapshot_files.hpp", True),
    ("granlab", "store/database.hpp", False),
    ("granlab", "spool/run_spool.hpp", False),
    ("granlab", "jobs/job_service.hpp", False),
]

failures = []
missing = sorted({t for t, _, _ in cases} - set(dirs))
if missing:
    failures.append(f"no include directories for {missing} in {dirs_file}")
for target, header, allowed in cases:
    if target not in dirs:
        continue
    with tempfile.NamedTemporaryFile("w", suffix=".cpp") as f:
        f.write(f'#include "{header}"\n')
        f.flush()
        flags = [f"-I{d}" for d in dirs[target]]
        r = subprocess.run([cxx, "-std=c++20", "-fsyntax-only", *flags, f.name],
                           capture_output=True, text=True)
    if allowed and r.returncode != 0:
        failures.append(f"{target} may include {header} but it does not compile:\n{r.stderr}")
    if not allowed and (r.returncode == 0 or "No such file" not in r.stderr):
        failures.append(f"{target} must not see {header}: rc {r.returncode}\n{r.stderr}")
    print(f"{target:18s} {'may' if allowed else 'must not'} include {header}: "
          f"{'compiles' if r.returncode == 0 else 'not found'}")

for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
