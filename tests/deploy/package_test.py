"""The Debian package as an admin meets it: `cpack -G DEB` in the build directory, its
contents, `dpkg -i` on this machine, the installed granlabd started with the installed config
(as the package's own user, its state where the unit puts it) and `granlab server status`
against it; then `dpkg -r`, which keeps the database. Needs root (dpkg -i).
    python3 -m pytest -c tests/pytest.ini tests/deploy/package_test.py --build-dir BUILD"""
import glob
import json
import os
import subprocess
import tempfile
import time

import pytest

WANT = ["./usr/bin/granlabd", "./usr/bin/granlab", "./usr/bin/granlab-sim",
        "./usr/lib/systemd/system/granlabd.service", "./etc/granlab/granlabd.json",
        "./usr/share/man/man1/granlabd.1.gz", "./usr/share/man/man1/granlab.1.gz",
        "./usr/share/doc/granlab/deploy.md",
        "./usr/lib/python3/dist-packages/granlab/__init__.py",
        "./usr/lib/python3/dist-packages/granlab/py.typed"]


def sh(*args, **kw):
    return subprocess.run(args, capture_output=True, text=True, timeout=300, **kw)


class TestDebianPackage:
    def test_builds_installs_serves_and_keeps_the_database_on_removal(self, build_dir):
        if os.geteuid() != 0:
            pytest.skip("dpkg -i needs root")
        if sh("dpkg-query", "-W", "-f=${Status}", "granlab").stdout.startswith("install ok"):
            pytest.skip("granlab is installed on this machine: the test installs and removes "
                        "its own package, it does not replace a real installation")
        out = tempfile.mkdtemp(prefix="granlab_deb_")
        r = sh("cpack", "-G", "DEB", "-B", out, cwd=build_dir)
        assert r.returncode == 0, r.stdout + r.stderr
        (deb,) = glob.glob(os.path.join(out, "granlab_*.deb"))
        files = sh("dpkg-deb", "-c", deb).stdout
        listed = {line.split()[-1] for line in files.splitlines()}
        assert set(WANT) <= listed, sorted(set(WANT) - listed)
        assert "/etc/granlab/granlabd.json" in sh("dpkg-deb", "-I", deb, "conffiles").stdout
        # The installed daemon below starts with this file: granlabd's reader is strict, so
        # every setting in it is one granlabd takes.
        cfg = json.loads(subprocess.run(f"dpkg-deb --fsys-tarfile {deb} | tar -xO "
                                        "./etc/granlab/granlabd.json", shell=True,
                                        capture_output=True, text=True).stdout)
        assert cfg["database"] == "/var/lib/granlab/granlab.db"
        installed = sh("dpkg", "-i", deb)
        assert installed.returncode == 0, installed.stdout + installed.stderr
        try:
            assert sh("id", "granlab").returncode == 0, "the package's user"
            verify = sh("systemd-analyze", "verify", "/usr/lib/systemd/system/granlabd.service")
            assert verify.returncode == 0 and not verify.stderr.strip(), verify.stderr
            page = subprocess.run("zcat /usr/share/man/man1/granlabd.1.gz", shell=True,
                                  capture_output=True, text=True).stdout
            assert ".SH NAME" in page and "\\-\\-executor" in page, page[:400]
            state = tempfile.mkdtemp(prefix="granlab_state_")
            os.chmod(state, 0o755)
            sh("chown", "granlab:granlab", state)
            port_file = os.path.join(state, "port")
            daemon = subprocess.Popen(
                ["runuser", "-u", "granlab", "--", "/usr/bin/granlabd", "--config",
                 "/etc/granlab/granlabd.json", "--port", "0", "--port-file", port_file,
                 "--database", os.path.join(state, "granlab.db")],
                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            try:
                deadline = time.time() + 20
                while not (os.path.exists(port_file) and open(port_file).read().strip()):
                    assert daemon.poll() is None, daemon.stdout.read()
                    assert time.time() < deadline, "the installed granlabd did not start"
                    time.sleep(0.1)
                server = f"http://127.0.0.1:{open(port_file).read().strip()}"
                status = sh("/usr/bin/granlab", "server", "status",
                            env=dict(os.environ, GRANLAB_SERVER=server))
                assert status.returncode == 0, status.stdout + status.stderr
                assert "0.1.0" in status.stdout and "workers" in status.stdout, status.stdout
                # The installed Python client, from Debian's python3, talks to it.
                py = subprocess.run(
                    ["/usr/bin/python3", "-c", "import granlab; c = granlab.Client(); "
                     "print(granlab.__file__, c.health()['ready'])"],
                    capture_output=True, text=True, cwd="/", env=dict(os.environ, GRANLAB_SERVER=server))
                assert py.returncode == 0, py.stderr
                assert py.stdout.startswith("/usr/lib/python3/dist-packages/granlab/") and "True" in py.stdout, py.stdout
            finally:
                daemon.terminate()
                daemon.wait(30)
            assert os.path.exists(os.path.join(state, "granlab.db"))
        finally:
            removed = sh("dpkg", "-r", "granlab")
        assert removed.returncode == 0, removed.stdout + removed.stderr
        assert not os.path.exists("/usr/bin/granlabd")
        assert os.path.exists(os.path.join(state, "granlab.db")), "removal keeps the database"
