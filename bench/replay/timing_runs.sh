#!/bin/sh
# bench/replay/timing_runs.sh BUILD_DIR ROUNDS [SECONDS] -- VARIANT...
#
# Replay timing at rate 1, repeated (docs/replay.md): inside a fresh network namespace,
# records SECONDS (default 20) of replay_bench_traffic (the system's topics and rates)
# once, then replays that recording ROUNDS times per variant, interleaved (A B A B ...),
# each with a subscriber of every periodic topic matched (replay_bench_traffic sub) and
# --timing-csv, and prints per run the load average, timing_p50/p99/max and the late
# episodes (bench/replay/timing_report.py: woke late vs. behind a slow write).
# A VARIANT is NAME=KITE_REPLAY_ARGS[;SUB_PRIO], e.g.
#   rt48='--rt-priority 48 --mlock --spin-us 100'   sub at normal priority
#   rt48_subrt='--rt-priority 48 --mlock --spin-us 100;30'   sub at SCHED_FIFO 30
# KITE_TIMING_PROBE=1 runs kite-bench-wakeup (SCHED_FIFO 47, just below a replay at 48;
# 1 ms wake-ups on each CPU) for the length of each replay: how long the machine kept a
# real-time thread off each CPU during that very run (docs/latency.md).
set -eu
BUILD=$(readlink -f "${1:?BUILD_DIR}")
ROUNDS=${2:?ROUNDS}
SECS=${3:-20}
HERE=$(readlink -f "$(dirname "$0")")
if [ "${KITE_BENCH_INNER:-}" != "1" ]; then
  KITE_BENCH_INNER=1 exec "$HERE/../../tests/netns/run_in_netns.sh" /bin/sh "$HERE/timing_runs.sh" "$@"
fi
shift 3
[ "${1:-}" = "--" ] && shift
BIN=$BUILD/bin
T=$(mktemp -d /tmp/kite_replay_timing.XXXXXX)
echo "== recording $SECS s of traffic (load average $(cut -d' ' -f1-3 /proc/loadavg))"
"$BIN/kite-recorder" --out "$T/all.mcap" --log-level warn > "$T/rec.out" 2>&1 &
R=$!
sleep 1.5
"$BIN/replay_bench_traffic" pub "$SECS" > "$T/pub.out"
kill -TERM $R
wait $R || true
"$BIN/kite-mcap" info "$T/all.mcap" | head -3
r=0
while [ $r -lt "$ROUNDS" ]; do
  for v in "$@"; do
    name=${v%%=*}
    rest=${v#*=}
    args=${rest%%;*}
    sub_prio=0
    case "$rest" in *";"*) sub_prio=${rest##*;} ;; esac
    "$BIN/replay_bench_traffic" sub $((SECS + 4)) "$sub_prio" > "$T/sub_${name}_$r.out" &
    S=$!
    sleep 1
    la=$(cut -d' ' -f1-3 /proc/loadavg)
    # Another session's kite system (SCHED_FIFO 40-45 on both CPUs) changes the picture.
    others=$(cat /proc/[0-9]*/comm 2>/dev/null | grep -c '^kite-tracking' || true)
    if [ "${KITE_TIMING_PROBE:-0}" = "1" ]; then
      "$BIN/kite-bench-wakeup" --seconds "$SECS" --priority 47 > "$T/probe_${name}_$r.out" 2>&1 &
    fi
    # shellcheck disable=SC2086
    "$BIN/kite-replay" "$T/all.mcap" --log-level warn --timing-csv "$T/timing_${name}_$r.csv" $args \
      > "$T/replay_${name}_$r.out" 2>&1 || echo "kite-replay $name: exit $?"
    wait $S || true
    echo "-- $name round $r (load $la, other kite systems at start: $others): $(grep timing_ "$T/replay_${name}_$r.out" | tr '\n' ' ')"
    python3 "$HERE/timing_report.py" "$T/timing_${name}_$r.csv" > "$T/report_${name}_$r.txt"
    sed -n '1,2p;$p' "$T/report_${name}_$r.txt" | sed 's/^/   /'
    if [ "${KITE_TIMING_PROBE:-0}" = "1" ]; then
      wait
      grep -E '^cpu|whole-machine stalls' "$T/probe_${name}_$r.out" | sed 's/^/   probe: /'
    fi
  done
  r=$((r + 1))
done
echo "files in $T"
