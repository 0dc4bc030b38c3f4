#!/bin/sh
# bench/replay/bench.sh [BUILD_DIR] [SECONDS]
#
# Figures of docs/replay.md, inside a fresh network namespace:
#  1. recorder cost: CPU time of kite-recorder recording every topic of the system's
#     traffic (replay_bench_traffic pub: 5 periodic topics at 100 Hz + config + health)
#     divided by the wall time, in % of one core;
#  2. missed deadlines of a deadline-requesting reader of the 5 periodic topics, without
#     and with the recorder running;
#  3. replay timing error at rate 1 (write time - scheduled time, p50/p99/max) of the
#     recording of step 1, with a subscriber matched; KITE_REPLAY_ARGS is passed to
#     kite-replay, e.g. "--rt-priority 48 --mlock --spin-us 100" (docs/replay.md).
# bench/replay/record_cost.sh: the same question on the whole system (kite-run x2).
set -eu
BUILD=${1:-$(dirname "$0")/../../build}
SECS=${2:-20}
BUILD=$(readlink -f "$BUILD")
HERE=$(readlink -f "$(dirname "$0")")
if [ "${KITE_BENCH_INNER:-}" != "1" ]; then
  KITE_BENCH_INNER=1 exec "$HERE/../../tests/netns/run_in_netns.sh" /bin/sh "$HERE/bench.sh" "$BUILD" "$SECS"
fi
BIN=$BUILD/bin
T=$(mktemp -d /tmp/kite_replay_bench.XXXXXX)
SUB_SECS=$((SECS - 4))

ticks() {  # utime + stime of PID [clock ticks]
  awk '{print $14 + $15}' "/proc/$1/stat"
}

traffic() {  # $1: tag; runs pub + sub, prints the sub's missed deadlines
  "$BIN/replay_bench_traffic" pub "$SECS" > "$T/pub_$1.out" &
  P=$!
  sleep 2
  "$BIN/replay_bench_traffic" sub "$SUB_SECS" > "$T/sub_$1.out"
  wait $P
  grep missed_deadlines "$T/sub_$1.out" | cut -d= -f2
}

echo "== 1. baseline: no recorder ($SECS s of traffic)"
MISSED_A=$(traffic base)
echo "missed_deadlines_without_recorder=$MISSED_A ($(grep received "$T/sub_base.out"))"

echo "== 2. with kite-recorder recording every topic"
"$BIN/kite-recorder" --out "$T/all.mcap" --log-level warn > "$T/rec.out" 2>&1 &
R=$!
sleep 1.5
C0=$(ticks $R); W0=$(date +%s.%N)
MISSED_B=$(traffic rec)
C1=$(ticks $R); W1=$(date +%s.%N)
kill -TERM $R; wait $R || true
HZ=$(getconf CLK_TCK)
CPU=$(awk -v c0="$C0" -v c1="$C1" -v w0="$W0" -v w1="$W1" -v hz="$HZ" 'BEGIN{printf "%.2f", 100*(c1-c0)/hz/(w1-w0)}')
echo "recorder_cpu_percent_of_one_core=$CPU"
echo "missed_deadlines_with_recorder=$MISSED_B ($(grep received "$T/sub_rec.out"))"
"$BIN/kite-mcap" info "$T/all.mcap" | head -20

echo "== 3. replay timing at rate 1"
"$BIN/replay_bench_traffic" sub $((SECS + 4)) > "$T/sub_replay.out" &
S=$!
sleep 1
"$BIN/kite-replay" "$T/all.mcap" --log-level warn --timing-csv "$T/timing.csv" ${KITE_REPLAY_ARGS:-} | tee "$T/replay.out"
wait $S || true
echo "files in $T"
