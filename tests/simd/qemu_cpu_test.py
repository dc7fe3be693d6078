#!/usr/bin/python3
"""granlab-sim on CPUs it does not run on natively (QEMU's user-mode emulator, Debian
qemu-user): Haswell has AVX2 but no AVX-512, Nehalem neither. On each it must take the widest
path that CPU has (--version and the summary's "simd" say which), never an illegal
instruction, and end a driven run on exactly the grains the native run ends on; GRANLAB_SIMD
naming a path the CPU lacks is an error message.

  qemu_cpu_test.py BUILD NATIVE

NATIVE: the build's GRANLAB_NATIVE. A -march=native build runs only on CPUs like the build
machine's, the whole program and not only the kernels: skipped (exit 77)."""
import hashlib
import json
import os
import subprocess
import sys
import tempfile

SCENE = {"preset": "ristow1997", "grains": {"count": 60}, "channel": {"length": 0.02016},
         "contact": {"kn": 1e4}, "integrator": {"kind": "verlet", "steps_per_contact": 25},
         "drive": {"amplitude": 0.01, "frequency": 5.0},
         "run": {"transient_cycles": 0, "measured_cycles": 1, "samples_per_cycle": 20}}
# CPU model -> the path it must take (QEMU 7.2's TCG emulates up to AVX2).
EXPECTED = {"Haswell": "avx2", "Nehalem": "scalar"}


def run(cmd, env=None):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=900,
                       env=dict(os.environ, **(env or {})))
    return p.returncode, p.stdout, p.stderr


def final_state(prefix, sim, work, tag):
    final = os.path.join(work, tag + ".csv")
    rc, out, err = run(prefix + [sim, os.path.join(work, "scene.json"), "--steps", "60000",
                                 "--save-final", final])
    assert rc == 0, f"{tag}: exit {rc}: {err[-2000:]}"
    summary = json.loads(out)
    return hashlib.sha256(open(final, "rb").read()).hexdigest(), summary["simd"]


def main():
    build = sys.argv[1]
    if len(sys.argv) > 2 and sys.argv[2].upper() in ("ON", "1", "TRUE", "YES"):
        print("skipped: built with GRANLAB_NATIVE=ON (-march=native), which runs only on this CPU")
        return 77
    sim = os.path.join(build, "server", "granlab-sim")
    qemu = "/usr/bin/qemu-x86_64"
    if not os.path.exists(qemu):
        print("qemu-x86_64 missing: deploy/install-deps.sh installs qemu-user")
        return 1
    with tempfile.TemporaryDirectory() as work:
        with open(os.path.join(work, "scene.json"), "w") as f:
            json.dump(SCENE, f)
        native, native_path = final_state([], sim, work, "native")
        print(f"native: {native_path}, final state {native[:16]}")
        for cpu, want in EXPECTED.items():
            prefix = [qemu, "-cpu", cpu]
            rc, out, err = run(prefix + [sim, "--version"])
            assert rc == 0 and f"kernels {want} " in out, (cpu, rc, out, err)
            digest, path = final_state(prefix, sim, work, cpu)
            assert path == want, (cpu, path)
            assert digest == native, f"{cpu} ({path}) ends on other grains than native ({native_path})"
            print(f"{cpu}: {path}, the same final state")
        # The test binary holds an avx512 copy of the passes too (tests/simd/wide_lanes.hpp): it
        # starts on a CPU without AVX-512 and skips what it cannot run.
        tests = os.path.join(build, "tests", "granlab_tests")
        if os.path.exists(tests):
            rc, out, err = run([qemu, "-cpu", "Haswell", tests, "--gtest_filter=WideContactLanes.*"])
            assert rc == 0 and "2 tests" in out and "SKIPPED" in out, (rc, out[-1500:], err[-1500:])
            print("granlab_tests on Haswell: starts, the AVX-512 lane checks skipped")
        rc, _, err = run([qemu, "-cpu", "Nehalem", sim, "--version"], env={"GRANLAB_SIMD": "avx2"})
        assert rc == 1 and "GRANLAB_SIMD is \"avx2\", which this CPU cannot run" in err, (rc, err)
        print("GRANLAB_SIMD=avx2 on Nehalem: refused by name")
    return 0


if __name__ == "__main__":
    sys.exit(main())
