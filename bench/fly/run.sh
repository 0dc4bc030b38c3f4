#!/bin/sh
# Realtime factor of the in-process closed loop (issue 4 "figures to reach"): flies the 300 s
# paper scenario with kite-fly and prints the wall-clock and CPU realtime factors and the
# flight figures from summary.json. Not a test (timing depends on the machine's load).
#
#   bench/fly/run.sh [BUILD_DIR] [SCENARIO]     (defaults: build, config/scenarios/paper_reelout.yaml)
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
scenario=${2:-$root/config/scenarios/paper_reelout.yaml}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/bin/kite-fly" --scenario "$scenario" --out "$out" --quiet
/usr/bin/python3 - "$out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print("kite-fly %s: %.0f s flown in %.2f s wall, %.2f s CPU" % (
    s["ablation"], s["duration_s"], s["wall_s"], s["cpu_s"]))
print("realtime factor: %.0fx (wall clock)  %.0fx (CPU time)" % (
    s["realtime_factor"], s["realtime_factor_cpu"]))
print("crashed %s  max_cmd_rate_over_lr %.4f  path error rms %.4f rad (%.2f m)" % (
    s["crashed"], s["max_cmd_rate_over_lr"], s["path_error_rms_rad"], s["path_error_rms_m"]))
print("K error rel rms %.3f  t_d error rel rms %.3f (vs t_d_eff + 0.1 s: %.3f)" % (
    s["K_error_rel_rms"], s["td_error_rel_rms"], s["td_error_rel_rms_vs_fit"]))
print("QP iterations max %d  guidance step p99 %.0f us (wall)" % (
    s["qp_iterations_max"], s["qp_time_us_p99"]))
PY
