#!/usr/bin/env bash
# tests/run-all.sh [CTEST ARGS...]: the project's test command (README, .ci/run).
# Configures build/ if needed, builds (incremental, -j2), then runs every CTest test:
# unit tests two at a time, then the integration tests (they start processes, count
# deadlines and measure latencies) one at a time so that they do not disturb each other
# on a 2-core machine. Extra arguments go to both ctest runs (e.g. -R config).
# Exit code: 0 when every test passed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
build=${KITE_BUILD_DIR:-build}
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" -j2

rc=0
echo "=== unit tests (ctest -LE integration -j2)"
ctest --test-dir "$build" --output-on-failure -j2 -LE integration "$@" || rc=1
echo "=== integration tests (ctest -L integration -j1)"
ctest --test-dir "$build" --output-on-failure -j1 -L integration "$@" || rc=1
if [ $rc -eq 0 ]; then
  echo "=== all tests passed"
else
  echo "=== some tests FAILED (see above)"
fi
exit $rc
