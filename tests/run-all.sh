#!/usr/bin/env bash
# tests/run-all.sh [CTEST ARGS...]: the project's test command (README, .ci/run).
# Configures build/ if needed, builds (incremental, -j2), then runs every CTest test:
# unit tests two at a time, then the integration tests (they start processes, count
# deadlines and measure latencies) one at a time so that they do not disturb each other
# on a 2-core machine. Extra arguments go to both ctest runs (e.g. -R config).
# Exit code: 0 when every test passed. A skipped test (exit 77, GTEST_SKIP, a missing
# dependency) is counted and listed; under CI (CI=true) or with KITE_FAIL_ON_SKIP=1 it fails
# the run unless its name matches a line of tests/allowed-skips.txt (the documented list).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
build=${KITE_BUILD_DIR:-build}
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" -j2

rc=0
logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
echo "=== unit tests (ctest -LE integration -j2)"
ctest --test-dir "$build" --output-on-failure -j2 -LE integration "$@" 2>&1 | tee "$logs/unit.log" || rc=1
[ "${PIPESTATUS[0]}" -eq 0 ] || rc=1
echo "=== integration tests (ctest -L integration -j1)"
ctest --test-dir "$build" --output-on-failure -j1 -L integration "$@" 2>&1 | tee "$logs/integration.log" || rc=1
[ "${PIPESTATUS[0]}" -eq 0 ] || rc=1

# Skips: ctest marks them "(Skipped)" or "(Not Run)" in its closing list.
# A name may hold spaces (value-parameterized gtests: "Suite.Case/(6, 1)").
mapfile -t skipped < <(cat "$logs"/*.log | sed -n -E 's/^[[:space:]]*[0-9]+ - (.+) \((Skipped|Not Run|Disabled)\)[[:space:]]*$/\1/p' | sort -u)
mapfile -t allowed < <(sed -e 's/[[:space:]]*#.*//' -e '/^[[:space:]]*$/d' tests/allowed-skips.txt)
bad=()
for t in "${skipped[@]}"; do
  ok=0
  for a in "${allowed[@]}"; do [[ "$t" =~ ^(${a})$ ]] && ok=1; done
  [ $ok -eq 1 ] || bad+=("$t")
done
echo "=== skipped: ${#skipped[@]} (${#bad[@]} not on tests/allowed-skips.txt)"
for t in "${skipped[@]}"; do echo "    $t"; done
if [ ${#bad[@]} -gt 0 ] && { [ "${CI:-}" = "true" ] || [ "${KITE_FAIL_ON_SKIP:-0}" = "1" ]; }; then
  echo "=== a skipped test is not a passed test: ${bad[*]}"
  rc=1
fi
if [ $rc -eq 0 ]; then
  echo "=== all tests passed"
else
  echo "=== some tests FAILED (see above)"
fi
exit $rc
