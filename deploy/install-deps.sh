#!/usr/bin/env bash
# Installs every Debian package granlab needs. Idempotent: packages already present are skipped,
# so a second run installs nothing.
#   deploy/install-deps.sh          build + test dependencies
#   deploy/install-deps.sh --bench  also the tools of bench/ (LAMMPS anchor, valgrind, wrk, hyperfine)
#   deploy/install-deps.sh --fuzz   also clang and libFuzzer (tests/fuzz/run_fuzz.sh)
set -euo pipefail

build_pkgs=(
  build-essential cmake ninja-build pkg-config python3
  python3-pytest python3-jsonschema  # tests/cli, tests/integration (responses vs openapi.json)
  python3-vtk9            # tests/cli/snapshot_cli_test.py: VTK's own reader loads our .vtp
  python3-requests python3-pandas python3-tqdm  # client/python (the granlab package)
  python3-mypy            # tests/python: the package's type hints checked
  python3-venv python3-setuptools  # tests/python: pip install of the package, offline
  python3-nbclient python3-nbformat python3-ipykernel python3-matplotlib  # tests/python: the notebook
  libboost-dev            # Boost 1.74: Asio + Beast (headers only)
  nlohmann-json3-dev libeigen3-dev
  libsqlite3-dev sqlite3 libsqlitecpp-dev
  libcli11-dev libspdlog-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  curl
  wrk                     # tests/integration/load_mix_test.py (bench/http_load_mix.sh)
  gnuplot-nox             # granlab plot, granlab movie (its frames)
  ffmpeg                  # granlab movie (the frames into an .mp4)
  chromium chromium-driver  # tests/integration/dashboard_browser_test.py (headless)
  help2man                # man pages from --help (cmake/granlab_package.cmake)
  nodejs                  # tests/openapi: openapi.json through an external OpenAPI validator
  qemu-user               # tests/simd: granlab-sim on a CPU without AVX-512, and one without AVX2
)
bench_pkgs=(lammps valgrind hyperfine linux-perf)
fuzz_pkgs=(clang libclang-rt-14-dev)

want=("${build_pkgs[@]}")
for arg in "$@"; do
  case $arg in
    --bench) want+=("${bench_pkgs[@]}") ;;
    --fuzz) want+=("${fuzz_pkgs[@]}") ;;
    -h|--help) sed -n '2,7p' "$0"; exit 0 ;;
    *) echo "install-deps.sh: unknown option '$arg' (allowed: --bench, --fuzz)" >&2; exit 1 ;;
  esac
done

missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#want[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The OpenAPI validator of tests/openapi, from the npm registry at its locked version; skipped
# when that version is already there.
top=$(cd "$(dirname "$0")/.." && pwd)
if ! command -v npm >/dev/null; then  # a nodejs that does not bundle npm (Debian's)
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends npm
fi
want_oav=$(sed -n 's/.*"@apidevtools\/swagger-parser": "\(.*\)".*/\1/p' "$top/tests/openapi/package.json")
installed=$top/tests/openapi/node_modules/@apidevtools/swagger-parser/package.json
have_oav=""
[ -f "$installed" ] && have_oav=$(sed -n 's/^ *"version": "\(.*\)".*/\1/p' "$installed" | head -1)
if [ "$want_oav" != "$have_oav" ]; then
  echo "install-deps: npm ci in tests/openapi (@apidevtools/swagger-parser $want_oav)"
  npm ci --prefix "$top/tests/openapi" --silent --no-audit --no-fund
fi
