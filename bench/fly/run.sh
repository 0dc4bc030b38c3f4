#!/bin/sh
# Realtime factor of the in-process closed loop (issue 4 "figures to reach"): flies the 300 s
# paper scenario with kite-fly RUNS times (default 3) and prints the wall-clock and CPU
# realtime factors of each run, their best and median, the load average, and the flight
# figures from summary.json (identical in every run: deterministic). Not a test (timing
# depends on the machine's load; the CPU figure much less than the wall clock).
#
#   bench/fly/run.sh [BUILD_DIR] [SCENARIO] [RUNS]
#   (defaults: build, config/scenarios/paper_reelout.yaml, 3)
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
scenario=${2:-$root/config/scenarios/paper_reelout.yaml}
runs=${3:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
load0=$(cut -d' ' -f1-3 /proc/loadavg)
i=1
while [ "$i" -le "$runs" ]; do
  "$build/bin/kite-fly" --scenario "$scenario" --out "$out/run$i" --quiet
  i=$((i + 1))
done
load1=$(cut -d' ' -f1-3 /proc/loadavg)
/usr/bin/python3 - "$out" "$runs" "$load0" "$load1" <<'PY'
import json, statistics, sys
out, runs = sys.argv[1], int(sys.argv[2])
ss = [json.load(open("%s/run%d/summary.json" % (out, i))) for i in range(1, runs + 1)]
s = ss[0]
for i, r in enumerate(ss, 1):
    print("run %d: %.0f s flown in %.2f s wall, %.2f s CPU: %.0fx wall, %.0fx CPU" % (
        i, r["duration_s"], r["wall_s"], r["cpu_s"], r["realtime_factor"], r["realtime_factor_cpu"]))
w = [r["realtime_factor"] for r in ss]
c = [r["realtime_factor_cpu"] for r in ss]
print("realtime factor (%s, %d runs): wall best %.0fx median %.0fx; CPU best %.0fx median %.0fx"
      % (s["ablation"], runs, max(w), statistics.median(w), max(c), statistics.median(c)))
print("load average before %s, after %s (2 cores)" % (sys.argv[3], sys.argv[4]))
print("crashed %s  max_cmd_rate_over_lr %.4f  path error rms %.4f rad (%.2f m), max %.3f rad" % (
    s["crashed"], s["max_cmd_rate_over_lr"], s["path_error_rms_rad"], s["path_error_rms_m"],
    s["path_error_max_rad"]))
print("K error rel rms %.3f  t_d error rel rms %.3f (vs t_d_eff + 0.1 s: %.3f)" % (
    s["K_error_rel_rms"], s["td_error_rel_rms"], s["td_error_rel_rms_vs_fit"]))
print("QP iterations max %d  guidance step p99 %.0f us (wall)" % (
    s["qp_iterations_max"], s["qp_time_us_p99"]))
keys = [k for k in s if k not in s["wall_clock_keys"]]
same = all(all(r[k] == s[k] for k in keys) for r in ss)
print("deterministic part identical in all runs: %s" % same)
PY
