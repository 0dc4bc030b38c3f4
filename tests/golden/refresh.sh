#!/bin/sh
# tests/golden/refresh.sh [BUILD_DIR] [SECONDS]
#
# Refreshes the committed golden recording ON PURPOSE (after an intended change of a
# core's behaviour): flies the real system with deploy/kite-run --record for a few
# seconds, checks that the file is small (< 1 MiB), that it replays green through
# golden.sh, and leaves tests/golden/flight.mcap for you to review and commit:
#   git diff --stat tests/golden/flight.mcap && build/bin/kite-mcap info tests/golden/flight.mcap
set -eu
BUILD=$(readlink -f "${1:-build}")
SECS=${2:-4}
HERE=$(readlink -f "$(dirname "$0")")
ROOT=$(readlink -f "$HERE/../..")
OUT=$HERE/flight.mcap
TMP=$(mktemp -d /tmp/kite_golden_refresh.XXXXXX)
"$ROOT/deploy/kite-run" --bin "$BUILD/bin" --duration "$SECS" --out "$TMP/run" --record "$TMP/flight.mcap" --quiet
"$BUILD/bin/kite-mcap" recover "$TMP/flight.mcap" "$TMP/fixed.mcap" >/dev/null 2>&1 || cp "$TMP/flight.mcap" "$TMP/fixed.mcap"
"$BUILD/bin/kite-mcap" doctor "$TMP/fixed.mcap"
SIZE=$(stat -c %s "$TMP/fixed.mcap")
if [ "$SIZE" -ge 1048576 ]; then echo "refresh: $SIZE bytes, over 1 MiB: use fewer SECONDS" >&2; exit 1; fi
"$HERE/golden.sh" "$BUILD" "$TMP/fixed.mcap"
cp "$TMP/fixed.mcap" "$OUT"
"$BUILD/bin/kite-mcap" info "$OUT"
echo "refresh: wrote $OUT ($SIZE bytes); review and commit it"
