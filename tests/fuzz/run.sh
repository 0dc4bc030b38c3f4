#!/usr/bin/env bash
# tests/fuzz/run.sh [SECONDS]: runs every libFuzzer target of tests/fuzz for SECONDS each
# (default 60, -max_total_time) on a scratch copy of its committed corpus
# (tests/fuzz/corpus/<target>/), from the build dir $KITE_FUZZ_BUILD_DIR (default
# build-fuzz, configured with -DCMAKE_CXX_COMPILER=clang++ -DKITE_FUZZ=ON). Any crash,
# sanitizer report, leak, timeout (-timeout=10 s per input) or out-of-memory (-rss_limit_mb)
# fails the run; the input that made it is left in $KITE_FUZZ_ARTIFACTS (default
# build-fuzz/artifacts) to be added to the corpus once fixed.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
secs=${1:-60}
build=${KITE_FUZZ_BUILD_DIR:-build-fuzz}
art=${KITE_FUZZ_ARTIFACTS:-$build/artifacts}
mkdir -p "$art"
rc=0
for t in hwlink mcap; do
  bin="$build/bin/fuzz-$t"
  [ -x "$bin" ] || { echo "fuzz: $bin missing (build target fuzz-$t)" >&2; exit 1; }
  work=$(mktemp -d)
  cp tests/fuzz/corpus/"$t"/* "$work"/
  echo "=== fuzz-$t: ${secs} s on $(ls "$work" | wc -l) seed inputs"
  if ! "$bin" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
      -print_final_stats=1 -artifact_prefix="$art/$t-" "$work" 2>&1 | tail -n 25; then
    echo "=== fuzz-$t FAILED (input in $art)"
    rc=1
  fi
  rm -rf "$work"
done
exit $rc
