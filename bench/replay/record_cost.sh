#!/bin/sh
# bench/replay/record_cost.sh [BUILD_DIR] [SECONDS]
#
# Does recording add missed deadlines? Flies the whole system twice with deploy/kite-run,
# the same scenario and duration (default 60 s), once without and once with --record
# (kite-recorder, every topic), and prints side by side, per topic, the missed deadlines
# the services reported (monitor: sum over the services' readers and writers), the
# latency measurement -> steering/command, the steering modes, and the recorder's CPU time
# in % of one core (its CPU seconds up to the stop / (SECONDS + 1.5 s settle before the
# simulator starts)). The load average before and after each run is printed: the machine
# is shared, and the baseline already shows what the load costs.
# KITE_RUN_ARGS (default "--rt", as deployed) is passed to both runs; KITE_RECORD_FIRST=1
# flies the recorded run first.
set -eu
HERE=$(readlink -f "$(dirname "$0")")
ROOT=$(readlink -f "$HERE/../..")
BUILD=$(readlink -f "${1:-$ROOT/build}")
SECS=${2:-60}
T=$(mktemp -d /tmp/kite_record_cost.XXXXXX)
run() {  # $1 tag, $2... extra kite-run options
  tag=$1
  shift
  echo "== $tag: load average $(cut -d' ' -f1-3 /proc/loadavg)"
  # shellcheck disable=SC2086
  "$ROOT/deploy/kite-run" --bin "$BUILD/bin" --duration "$SECS" --out "$T/$tag" --quiet \
    ${KITE_RUN_ARGS:---rt} "$@" || echo "kite-run $tag: exit $? (figures still read)"
  echo "   after: load average $(cut -d' ' -f1-3 /proc/loadavg)"
}
if [ "${KITE_RECORD_FIRST:-0}" = "1" ]; then  # the other order, to see drift of the load
  run with --record "$T/all.mcap"
  run without
else
  run without
  run with --record "$T/all.mcap"
fi
python3 - "$T" "$SECS" <<'PY'
import json, os, sys
t, secs = sys.argv[1], float(sys.argv[2])
s = {k: json.load(open(os.path.join(t, k, "summary.json"))) for k in ("without", "with")}
topics = sorted(set(s["without"]["deadline_missed"]) | set(s["with"]["deadline_missed"]))
print("%-28s %10s %10s" % ("missed deadlines per topic", "without", "with"))
tot = {"without": 0, "with": 0}
for tp in topics:
    a = s["without"]["deadline_missed"].get(tp, 0)
    b = s["with"]["deadline_missed"].get(tp, 0)
    tot["without"] += a
    tot["with"] += b
    print("%-28s %10d %10d" % (tp, a, b))
print("%-28s %10d %10d" % ("total", tot["without"], tot["with"]))
for key in ("p50", "p99", "max"):
    print("%-28s %10s %10s" % ("latency " + key + " [us]", s["without"]["latency_us"].get(key),
                                s["with"]["latency_us"].get(key)))
print("%-28s %10s %10s" % ("steering modes", s["without"].get("steering_modes"),
                            s["with"].get("steering_modes")))
print("%-28s %10s %10s" % ("completed", s["without"]["completed"], s["with"]["completed"]))
cpu = s["with"]["cpu_s"].get("recorder")
if cpu is None:
    print("recorder_cpu_percent_of_one_core=n/a (recorder not running at the end)")
else:
    print("recorder_cpu_s=%.2f" % cpu)
    print("recorder_cpu_percent_of_one_core=%.2f" % (100.0 * cpu / (secs + 1.5)))
PY
"$BUILD/bin/kite-mcap" info "$T/all.mcap" | head -25
echo "files in $T"
