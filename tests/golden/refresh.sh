#!/bin/sh
# tests/golden/refresh.sh [BUILD_DIR] [SECONDS]
#
# Refreshes the committed golden recording ON PURPOSE (after an intended change of a
# core's behaviour). One command from a clean tree:
#   tests/golden/refresh.sh build            # BUILD_DIR default: build
# 1. configures BUILD_DIR if it has no CMakeCache.txt (Release, Ninja, ccache if present)
#    and builds only what the flight and the golden tests need (-j ${KITE_JOBS:-2});
# 2. flies the real system with deploy/kite-run --rt --record for SECONDS (default 3) --
#    the real-time levers fall back gracefully where SCHED_FIFO is refused;
# 3. recovers/doctors the file, refuses it above 1 MiB or if it is not nominal (every
#    kite/state answered by one heading command; no steering/command in FALLBACK / FAULT /
#    STARTING after the tracking loop's first NORMAL one: the golden replay does not feed
#    steering/command, GuidanceCore header);
# 4. runs golden.sh (estimator + mpc_guidance) on it, then copies it to
#    tests/golden/flight.mcap for you to review and commit:
#   git diff --stat tests/golden/flight.mcap && BUILD/bin/kite-mcap info tests/golden/flight.mcap
# Afterwards `ctest --test-dir BUILD -R golden_` runs both golden tests.
# KITE_NO_BUILD=1 uses the binaries as they are. KITE_RUN_ARGS replaces the default kite-run options "--rt"; KITE_REFRESH_TRIES (10) flights
# are tried before giving up on a non-nominal one (a loaded machine).
set -eu
HERE=$(readlink -f "$(dirname "$0")")
ROOT=$(readlink -f "$HERE/../..")
BUILD=$(readlink -m "${1:-$ROOT/build}")
SECS=${2:-3}
OUT=$HERE/flight.mcap
TARGETS="kite-sensor_acquisition kite-estimator kite-path_planner kite-mpc_guidance
         kite-tracking_loop kite-kite_sim kite-monitor kite-recorder kite-replay kite-mcap"
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  LAUNCH=""
  if command -v ccache >/dev/null 2>&1; then
    LAUNCH="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache"
  fi
  # shellcheck disable=SC2086
  cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release $LAUNCH
fi
if [ "${KITE_NO_BUILD:-0}" != "1" ]; then
  # shellcheck disable=SC2086
  cmake --build "$BUILD" -j "${KITE_JOBS:-2}" --target $TARGETS
fi
TMP=$(mktemp -d /tmp/kite_golden_refresh.XXXXXX)
TRIES=${KITE_REFRESH_TRIES:-10}
i=1
while :; do
  rm -rf "$TMP/run" "$TMP/flight.mcap" "$TMP/fixed.mcap"
  # shellcheck disable=SC2086
  "$ROOT/deploy/kite-run" --bin "$BUILD/bin" --duration "$SECS" --out "$TMP/run" \
    --record "$TMP/flight.mcap" --quiet ${KITE_RUN_ARGS:---rt}
  "$BUILD/bin/kite-mcap" recover "$TMP/flight.mcap" "$TMP/fixed.mcap" >/dev/null 2>&1 ||
    cp "$TMP/flight.mcap" "$TMP/fixed.mcap"
  "$BUILD/bin/kite-mcap" doctor "$TMP/fixed.mcap"
  SIZE=$(stat -c %s "$TMP/fixed.mcap")
  if [ "$SIZE" -ge 1048576 ]; then echo "refresh: $SIZE bytes, over 1 MiB: use fewer SECONDS" >&2; exit 1; fi
  if "$HERE/nominal.sh" "$BUILD/bin/kite-mcap" "$TMP/fixed.mcap"; then break; fi
  if [ "$i" -ge "$TRIES" ]; then echo "refresh: no nominal flight in $TRIES tries" >&2; exit 1; fi
  i=$((i + 1))
  echo "refresh: flight not nominal, flying again ($i/$TRIES)"
done
"$HERE/golden.sh" "$BUILD" "$TMP/fixed.mcap"
cp "$TMP/fixed.mcap" "$OUT"
"$BUILD/bin/kite-mcap" info "$OUT"
echo "refresh: wrote $OUT ($SIZE bytes); review and commit it"
