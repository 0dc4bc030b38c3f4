#!/bin/sh
# kite_fly_exit.sh KITE_FLY SOURCE_DIR: the kite-fly process itself (not the library the
# closed-loop test links), on short flights: it must exit 0 and leave a complete run
# directory. Guards the "segfault at exit after writing the summary" of issue 4 (exit code
# 139 with summary.json present), which an in-process test cannot see.
#  1. paper scenario, 25 s, a snapshot inside the flight (Fig. 5/6 path of the writer);
#  2. --ablation on 3 s: six flights in one process, each Flight destroyed before the next;
#  3. a bad --set is exit code 2 (configuration error), not a crash.
set -u
fly=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail=0
check() {  # check NAME DIR DURATION ROWS
  s="$2/summary.json"
  if [ ! -s "$s" ]; then echo "FAIL $1: no $s"; fail=1; return; fi
  /usr/bin/python3 - "$s" "$3" <<'PY' || { echo "FAIL $1: summary"; fail=1; }
import json, sys
s = json.load(open(sys.argv[1]))
assert s["duration_s"] == float(sys.argv[2]), s["duration_s"]
assert s["crashed"] is False
assert s["max_cmd_rate_over_lr"] <= 1.0 + 1e-6, s["max_cmd_rate_over_lr"]
for k in ("path_error_rms_rad", "K_error_rel_rms", "td_error_rel_rms", "realtime_factor"):
    assert k in s, k
PY
  rows=$(wc -l < "$2/timeseries.csv")
  if [ "$rows" -ne "$4" ]; then echo "FAIL $1: timeseries.csv has $rows lines, want $4"; fail=1; fi
}

"$fly" --quiet --scenario "$src/config/scenarios/paper_reelout.yaml" --duration 25 \
  --snapshots 12 --out "$out/paper" > "$out/paper.log" 2>&1
rc=$?
if [ "$rc" -ne 0 ]; then echo "FAIL paper: exit code $rc"; cat "$out/paper.log"; fail=1; fi
check paper "$out/paper" 25.0 2501
if ! grep -q '"delay_prediction"' "$out/paper/snapshots.json"; then
  echo "FAIL paper: no snapshot in snapshots.json"; fail=1
fi

"$fly" --quiet --ablation --scenario "$src/config/scenarios/constant_line.yaml" --duration 3 \
  --out "$out/abl" > "$out/abl.md" 2> "$out/abl.log"
rc=$?
if [ "$rc" -ne 0 ]; then echo "FAIL ablation: exit code $rc"; cat "$out/abl.log"; fail=1; fi
for a in full no_delay_compensation no_rate_bound frozen_parameters unconstrained c0_maximising_lr; do
  [ -s "$out/abl/$a/summary.json" ] || { echo "FAIL ablation: no $a/summary.json"; fail=1; }
done
grep -q '(f) C0 maximising l_r' "$out/abl.md" || { echo "FAIL ablation: no table"; fail=1; }

"$fly" --quiet --set cascade.c0_margn=0.5 --out "$out/bad" > /dev/null 2>&1
rc=$?
if [ "$rc" -ne 2 ]; then echo "FAIL bad key: exit code $rc, want 2"; fail=1; fi

[ "$fail" -eq 0 ] && echo "kite-fly exit test: ok"
exit "$fail"
