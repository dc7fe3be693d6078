#!/bin/bash
# Writes tests/daemon/schema_fixtures/schema-NN.sqlite for every earlier schema version by
# checking out the commit that introduced it, building its granlabd (no tests, -O1) and running
# write_fixture.py against it. Slow (a build per version); run by hand when a schema is added:
#   tests/daemon/schema_fixtures/make_fixtures.sh [SCHEMA ...]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(git -C "$here" rev-parse --show-toplevel)
work=${FIXTURE_WORK:-/tmp/granlab-schema-fixtures}
# schema version -> the commit that introduced it (git log -S on its migration's comment)
declare -A commit=(
  [1]=0a9d1f1 [2]=33d2220 [3]=753888d [4]=4cef838 [5]=a2d76a0 [6]=bf48e88
  [7]=2c78173 [8]=5cc19dd [9]=fa1e572 [10]=59982f4 [11]=48c535c [12]=11251ce
)
versions=("$@")
[ ${#versions[@]} -gt 0 ] || versions=("${!commit[@]}")
mkdir -p "$work"
for v in "${versions[@]}"; do
  c=${commit[$v]}
  out=$(printf '%s/schema-%02d.sqlite' "$here" "$v")
  src="$work/src-$v"
  [ -d "$src" ] || git -C "$repo" worktree add --detach "$src" "$c" >/dev/null
  cmake -S "$src" -B "$src/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" -DGRANLAB_NATIVE=OFF \
    -DGRANLAB_BUILD_TESTS=OFF -DGRANLAB_BUILD_BENCH=OFF >"$work/cmake-$v.log"
  nice ninja -C "$src/build" granlabd >"$work/build-$v.log"
  /usr/bin/python3 "$here/write_fixture.py" "$src/build/server/granlabd" "$v" "$out"
  echo "schema $v from $(git -C "$repo" log -1 --format='%h %ad' --date=short "$c")"
done
