#!/bin/sh
# tests/golden/golden.sh BUILD_DIR [RECORDING]
#
# Golden replay tests (docs/replay.md), inside a fresh network namespace:
#  1. estimator: kite/measurement (+ steering/command, the applied delta it reads) of
#     the committed flight replayed in lockstep into a fresh kite-estimator must give the
#     recorded kite/state bit for bit (all but header.publish_stamp_ns);
#  2. mpc_guidance: kite/state, model/parameters, guidance/reference_path and
#     guidance/limits (NOT steering/command: the guidance's command history is its own
#     commands, GuidanceCore header) replayed in lockstep into a fresh kite-mpc_guidance
#     must give the recorded guidance/heading_command bit for bit (all but
#     header.publish_stamp_ns and solver.solve_time_us, wall-clock diagnostics).
# Exit 0 pass, 1 a difference (kite-replay names the topic and seq), 77 skipped
# (service binaries or recording missing).
set -eu
BUILD=$(readlink -f "${1:-build}")
HERE=$(readlink -f "$(dirname "$0")")
REC=$(readlink -f "${2:-$HERE/flight.mcap}" 2>/dev/null || echo "${2:-$HERE/flight.mcap}")
if [ "${KITE_GOLDEN_INNER:-}" != "1" ]; then
  KITE_GOLDEN_INNER=1 exec "$HERE/../netns/run_in_netns.sh" /bin/sh "$HERE/golden.sh" "$BUILD" "$REC" "${3:-all}"
fi
BIN=$BUILD/bin
for b in kite-replay kite-estimator kite-mpc_guidance; do
  if [ ! -x "$BIN/$b" ]; then echo "golden: $BIN/$b not built: skipped"; exit 77; fi
done
if [ ! -f "$REC" ]; then echo "golden: no recording $REC (tests/golden/refresh.sh): skipped"; exit 77; fi
T=$(mktemp -d /tmp/kite_golden.XXXXXX)
FAIL=0
# Secured as a flight is (docs/security.md): the replay and the service under test
# authenticate with a fresh keystore; the data (and so the comparison) is unchanged.
# KITE_GOLDEN_INSECURE=1 replays without DDS Security.
SEC=""
if [ "${KITE_GOLDEN_INSECURE:-}" != "1" ]; then
  python3 "$HERE/../../deploy/security/kite-keystore" init "$T/keystore" --bin "$BIN" >/dev/null ||
    { echo "golden: kite-keystore init failed"; exit 1; }
  SEC="--set dds.security.enabled=true --set dds.security.keystore=$T/keystore"
fi

lockstep() {  # $1 service, $2 inputs, $3 trigger, $4 output, $5 extra replay options
  # shellcheck disable=SC2086
  "$BIN/kite-$1" --log-level warn $SEC > "$T/$1.log" 2>&1 &
  S=$!
  # shellcheck disable=SC2086
  if "$BIN/kite-replay" "$REC" $SEC --lockstep --topics "$2" --lockstep-trigger "$3" \
       --lockstep-output "$4" ${5:-} --compare --out "$T/$1_out.mcap" > "$T/$1_replay.out" 2>&1; then
    echo "golden $1: PASS ($(grep compare_equal "$T/$1_replay.out"))"
  else
    echo "golden $1: FAIL"; cat "$T/$1_replay.out"; FAIL=1
  fi
  kill -TERM $S 2>/dev/null || true
  wait $S 2>/dev/null || true
}

# $3 selects one service (estimator | mpc_guidance | all); CTest runs them as two tests.
WHICH=${3:-all}
if [ "$WHICH" = estimator ] || [ "$WHICH" = all ]; then
  lockstep estimator "kite/measurement,steering/command" kite/measurement kite/state
fi
[ "$WHICH" = mpc_guidance ] || [ "$WHICH" = all ] || { echo "outputs in $T"; exit $FAIL; }
# The replay starts at the kite/state of the first solved heading command: until then the
# live guidance had no path (DDS delivered the transient-local path to it later than to the
# recorder), and an unsolved step leaves no trace in GuidanceCore, so a fresh guidance that
# gets path, limits and parameters at t0 (the latest ones before --start) is in the same
# state. The recorded heading commands before that are not compared.
START=$("$BIN/kite-mcap" cat "$REC" | python3 -c '
import json, sys
t0 = None
state_log = {}
for line in sys.stdin:
    m = json.loads(line)
    if t0 is None:
        t0 = m["log_time"]
    d = m["data"]
    if m["topic"] == "kite/state":
        state_log[d["header"]["seq"]] = m["log_time"]
    elif m["topic"] == "guidance/heading_command" and d["path_version"] > 0:
        seq = d["header"]["seq"]
        if seq in state_log:
            print("%.9f" % max(0.0, (state_log[seq] - t0) * 1e-9 - 1e-6))
            break
')
echo "golden mpc_guidance: from the first solved state, --start ${START:-0} s"
lockstep mpc_guidance "kite/state,model/parameters,guidance/reference_path,guidance/limits" \
  kite/state guidance/heading_command "--start ${START:-0} --compare-ignore solver.solve_time_us"  # solve wall time: diagnostics
echo "outputs in $T"
exit $FAIL
