#!/bin/sh
# bench/system/nominal_run.sh [--rt] [--duration S] [--bin DIR] [--probe]
#
# The 10-minute nominal run of the whole system (all services + the simulator, real
# time, paper scenario) through deploy/kite-run, then the figures of issue 5: end-to-end
# latency (measurement stamp -> steering/command publication) p50/p99/max and missed
# deadlines per topic. --rt turns the real-time levers on (SCHED_FIFO, CPU affinity,
# mlockall; refused levers are logged as warnings; --rt-plan P picks the plan of
# deploy/kite-run, default pipeline). Prints the load average before and after (the
# machine is shared). Not run by CI (10 minutes).
# Targets on the 2-core machine: p99 <= 2 ms, zero missed deadlines (docs/latency.md).
set -eu
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
DURATION=600
EXTRA=""
PROBE=0
BIN=""
while [ "$#" -gt 0 ]; do
  case "$1" in
    --rt) EXTRA="$EXTRA --rt" ;;
    --rt-plan) EXTRA="$EXTRA --rt-plan $2"; shift ;;
    --duration) DURATION=$2; shift ;;
    --bin) EXTRA="$EXTRA --bin $2"; BIN=$2; shift ;;
    --probe) PROBE=1 ;;
    *) echo "usage: $0 [--rt] [--rt-plan P] [--duration S] [--bin DIR] [--probe]" >&2; exit 2 ;;
  esac
  shift
done
OUT=${OUT:-/tmp/kite_bench_system_$$}
mkdir -p "$OUT"
echo "start $(date -u +%H:%M:%S) UTC, load average $(cut -d' ' -f1-3 /proc/loadavg)"
if [ "$PROBE" = 1 ]; then
  "${BIN:-$ROOT/build/bin}/kite-bench-wakeup" --seconds "$((DURATION + 8))" --log "$OUT/probe.log" \
    > "$OUT/probe.txt" 2>&1 &
  PROBE_PID=$!
fi
"$ROOT/deploy/kite-run" --duration "$DURATION" --out "$OUT" $EXTRA
if [ "$PROBE" = 1 ]; then
  wait "$PROBE_PID" || true
  cat "$OUT/probe.txt"
  python3 "$ROOT/bench/system/stall_correlate.py" "$OUT" "$OUT/probe.log"
fi
echo "end $(date -u +%H:%M:%S) UTC, load average $(cut -d' ' -f1-3 /proc/loadavg); run in $OUT"
python3 - "$OUT/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
l = s["latency_us"]
print(f"end-to-end latency [us]: p50 {l['p50']:.0f}  p99 {l['p99']:.0f}  max {l['max']:.0f}  ({l.get('samples', 0)} samples)")
print("missed deadlines per topic:")
for t, n in sorted(s["deadline_missed"].items()):
    print(f"  {t:28s} {n}")
print(f"rt levers: {s['rt_levers']} (plan {s.get('rt_plan')}), completed: {s['completed']}, crashed: {s['crashed']}")
print(f"steering modes: {s['steering_modes']}, path error rms {s['path_error_rms_rad']:.4f} rad")
PY
