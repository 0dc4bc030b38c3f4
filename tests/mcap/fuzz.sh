#!/usr/bin/env bash
# Builds the kite_mcap fuzzers with clang (libFuzzer + ASan + UBSan) and runs each for a
# bounded time. Usage: tests/mcap/fuzz.sh [SECONDS_PER_TARGET=60] [reader|idl_cdr|all]
# Build and corpora go to $FUZZ_DIR (default build-fuzz-mcap/, ignored by git). Crashes
# are written there as crash-* and make the script exit non-zero.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
secs=${1:-60}
which=${2:-all}
out=${FUZZ_DIR:-$here/build-fuzz-mcap}
CXX=${CXX_FUZZ:-clang++}
mkdir -p "$out"
command -v "$CXX" >/dev/null || { echo "fuzz.sh: $CXX not found" >&2; exit 2; }

lib_src=("$here"/common/mcap/{compression,writer,reader,damage,recover,idl,cdr}.cpp)
flags=(-std=c++17 -O1 -g -fno-omit-frame-pointer -I"$here/common" -I"$here/tests/mcap")
san=(-fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
libs=(-lz -llz4 -lzstd)

# Rebuild a target only when a source is newer than its binary.
build() {
  local name=$1
  if [ -x "$out/$name" ] && [ -z "$(find "$here/common/mcap" "$here/tests/mcap/$name.cpp" -newer "$out/$name" -name '*.[ch]pp' | head -1)" ]; then
    return
  fi
  echo "fuzz.sh: building $name in $out"
  "$CXX" "${flags[@]}" "${san[@]}" "${lib_src[@]}" "$here/tests/mcap/$name.cpp" "${libs[@]}" -o "$out/$name"
}
build fuzz_reader
build fuzz_idl_cdr

# Seeds: the sample recording in each compression, plus cut and summary-less variants.
seeds="$out/seeds_reader"
if [ ! -d "$seeds" ]; then
  mkdir -p "$seeds"
  "$CXX" "${flags[@]}" "${lib_src[@]}" "$here/tests/mcap/make_sample.cpp" "${libs[@]}" -o "$out/make_sample"
  for c in none lz4 zstd; do
    "$out/make_sample" "$seeds/sample_$c.mcap" "$out/expect_$c.json" "$c"
    size=$(stat -c %s "$seeds/sample_$c.mcap")
    head -c $((size / 2)) "$seeds/sample_$c.mcap" > "$seeds/cut_$c.mcap"
    head -c $((size - 200)) "$seeds/sample_$c.mcap" > "$seeds/nosummary_$c.mcap"
  done
fi
seeds_idl="$out/seeds_idl_cdr"
if [ ! -d "$seeds_idl" ]; then
  mkdir -p "$seeds_idl"
  for f in "$here"/idl/*.idl; do { printf '\x00'; cat "$f"; } > "$seeds_idl/$(basename "$f").txt"; done
  printf '\x01\x00\x00\x01\x00\x00\x07\x00\x00\x00\x00\x00\x00\x00' > "$seeds_idl/cdr0"
  printf '\x01\x01\x00\x01\x00\x00\x05\x00\x00\x00\x02\x00\x00\x00' > "$seeds_idl/cdr1"
fi

rc=0
run() {
  local name=$1 corpus=$2 seedsdir=$3
  mkdir -p "$corpus"
  echo "fuzz.sh: running $name for ${secs}s"
  (cd "$out" && "./$name" -max_total_time="$secs" -rss_limit_mb=2048 -max_len=131072 -timeout=10 \
      -print_final_stats=1 "$corpus" "$seedsdir" 2>&1 | tail -25) || rc=1
}
if [ "$which" = all ] || [ "$which" = reader ]; then run fuzz_reader "$out/corpus_reader" "$seeds"; fi
if [ "$which" = all ] || [ "$which" = idl_cdr ]; then run fuzz_idl_cdr "$out/corpus_idl_cdr" "$seeds_idl"; fi
ls "$out"/crash-* "$out"/leak-* "$out"/timeout-* 2>/dev/null && rc=1
exit $rc
