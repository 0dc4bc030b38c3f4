#!/bin/bash
# two_hosts_system.sh BIN_DIR SOURCE_DIR [SECONDS]
#
# The real ground station over two "hosts" (tests/multihost/netns_pair.sh: namespaces
# A 10.231.0.1 and B 10.231.0.2 joined by a veth, inside an outer unshare -n): host map
# tests/multihost/system_map.yaml rendered by deploy/hosts/render.py into one `dds`
# config overlay per service (A: kite_sim, sensor_acquisition, estimator, tracking_loop;
# B: path_planner, mpc_guidance, kite-monitor), constant-line scenario, SECONDS (default
# 20) of flight, with the real-time levers of deploy/kite-run --rt (SCHED_FIFO, CPU
# affinity, mlockall; refused levers only warn). Passes when
#  - every process ran to the end and stopped on SIGTERM (exit 0);
#  - the kite flew: not crashed, above the ground, path error finite, >= 2 azimuth
#    crossings, most steering commands NORMAL (from the MPC plan, which lives on B);
#  - the deadlines of the cross-host 100 Hz topics held: kite/state and steering/command
#    read by mpc_guidance (A -> B), guidance/heading_command read by tracking_loop
#    (B -> A); a reader's miss counts as explained only when its writer (or the clock,
#    kite/measurement) missed too within the same health period, or the machine itself
#    stalled then (kite-bench-wakeup --log beside the run: a SCHED_FIFO 46 thread per CPU
#    held off for over 5 ms: the reader's process could not run either), and no UDP
#    datagram was dropped in either namespace (UDP InErrors, which include RcvbufErrors;
#    a failure names the sockets that dropped, sampled every 0.5 s): the network adds none;
#  - the samples crossed the veth (B's UDP InDatagrams; /dev/shm is shared by the
#    namespaces, so SHM alone would not prove the network path);
#  - every UDP socket of each namespace is on its host's address or its own loopback.
#
# MODE standby (4th argument; issue 14): the MPC owner (instance a, strength 10) on B, a hot
# standby of it (instance b, strength 5, its own identity mpc_guidance.b) and the monitor on
# A (tests/multihost/standby_map.yaml); at half the flight B's link goes down (vethB down).
# Passes when every process ran to the end and stopped on SIGTERM, the kite flew (not
# crashed, no FAULT cycle) and the tracking loop on A steered from guidance after the link
# went down: at least 90 % NORMAL cycles from 1 s after it, which only A's standby MPC can
# have provided (without it the tracking loop falls back to the last plan, then to the
# zenith). The cross-host deadline and UDP checks are not made in this mode (the link is cut).
# Exit 77 (skipped) when the binaries are missing or the services do not bind the `dds`
# config section (probed with --check-config).
set -u
BIN=$1
SRC=$2
SECS=${3:-20}
MODE=${4:-system}
SERVICES_A="kite_sim sensor_acquisition estimator tracking_loop"
SERVICES_B="path_planner mpc_guidance monitor"
MAP="$SRC/tests/multihost/system_map.yaml"
if [ "$MODE" = standby ]; then
  SERVICES_A="kite_sim sensor_acquisition estimator tracking_loop monitor"
  SERVICES_B="path_planner mpc_guidance"
  MAP="$SRC/tests/multihost/standby_map.yaml"
fi
SCEN="$SRC/config/scenarios/constant_line.yaml"

if [ "${KITE_MH_INNER:-}" != "1" ]; then
  for s in $SERVICES_A $SERVICES_B; do
    [ -x "$BIN/kite-$s" ] || { echo "SKIP: $BIN/kite-$s not built"; exit 77; }
  done
  if ! "$BIN/kite-estimator" --config "$SRC/config/default.yaml" \
       --set 'dds.allowed_addresses=[127.0.0.1]' --check-config >/dev/null 2>&1; then
    echo "SKIP: the services do not bind the dds config section yet (dds.allowed_addresses)"
    exit 77
  fi
fi
export KITE_MH_TIMEOUT=$((SECS + 50))  # + the keystore (kite-keystore init)
. "$(dirname "$(readlink -f "$0")")/netns_pair.sh"

DOMAIN=$((40 + RANDOM % 150))
PORT=$((20000 + RANDOM % 20000))
# Secured (docs/security.md): one keystore for the map, each host gets only its own keys.
INST_ARG=()
[ "$MODE" = standby ] && INST_ARG=(--instances b)
python3 "$SRC/deploy/security/kite-keystore" init "$OUT/keystore" --bin "$BIN" --hosts "$MAP" \
  "${INST_ARG[@]}" >/dev/null || { echo "FAIL: kite-keystore init"; exit 1; }
# The standby's identity (the grant of mpc_guidance) goes to host A, where it runs.
[ "$MODE" = standby ] && cp -r "$OUT/keystore/identities/mpc_guidance.b" "$OUT/keystore/hosts/A/identities/"
# KITE_MH_INSECURE=1: render without DDS Security (for comparisons).
for h in A B; do
  SEC_ARG=(--keystore "$OUT/keystore/hosts/$h")
  [ "${KITE_MH_INSECURE:-}" = 1 ] && SEC_ARG=(--insecure)
  python3 "$SRC/deploy/hosts/render.py" "$MAP" $h --out-dir "$OUT/$h" "${SEC_ARG[@]}" ||
    { echo "FAIL: render $h"; exit 1; }
done
declare -A PID_OF
# Real-time levers as deploy/kite-run --rt (RT_PLANS["pipeline"] there): the plant and
# the 100 Hz critical path on CPU 1, priorities rising downstream; MPC and planner on CPU 0
# (clamped to the CPUs present).
NCPU=$(nproc)
rt_args() {
  local prio=0 cpu=-1
  case "$1" in
    kite_sim) prio=42 cpu=1 ;;
    sensor_acquisition) prio=43 cpu=1 ;;
    estimator) prio=44 cpu=1 ;;
    tracking_loop) prio=45 cpu=1 ;;
    mpc_guidance) prio=40 cpu=0 ;;
    path_planner) prio=20 cpu=0 ;;
  esac
  [ "$cpu" -ge "$NCPU" ] && cpu=-1
  echo "--mlock"
  [ "$prio" -gt 0 ] && echo "--rt-priority $prio"
  [ "$cpu" -ge 0 ] && echo "--cpu $cpu"
}
start() {  # start HOST SERVICE EXTRA...   (KEY=NAME start ...: another instance, its own log)
  local h=$1 s=$2 key=${KEY:-$2}
  shift 2
  local ns=$NS_A
  [ "$h" = B ] && ns=$NS_B
  # shellcheck disable=SC2046
  # nsenter execs the service (no fork without -p): $! is the service itself, so the
  # SIGTERM below and `wait` see the service, not a subshell.
  nsenter -t "$ns" -n "$BIN/kite-$s" --config "$SRC/config/default.yaml" --overlay "$SCEN" \
    --overlay "$OUT/$h/$s.yaml" --set "dds.domain_id=$DOMAIN" --log-level warn \
    $(rt_args "$s") "$@" > "$OUT/$key.log" 2>&1 &
  PID_OF[$key]=$!
  PIDS="$PIDS $!"
}
# The machine's own stalls, beside the run (not in a namespace: it only sleeps and wakes).
PROBE_PID=""
if [ -x "$BIN/kite-bench-wakeup" ]; then
  "$BIN/kite-bench-wakeup" --seconds $((SECS + 6)) --log "$OUT/probe.log" > "$OUT/probe.txt" 2>&1 &
  PROBE_PID=$!
fi
udp_errors() {  # InErrors of a namespace (it includes RcvbufErrors: one drop counts once)
  awk '/^Udp: [0-9]/ { print $4 }' "/proc/$1/net/snmp"
}
# Which sockets dropped (the drops column of /proc/net/udp, sampled every 0.5 s while the
# services hold them): per socket its port and owner, so a failure names the receiver.
drops_report() {  # drops_report HOST NSPID
  awk 'NR > 1 && $NF > 0 { split($2, a, ":"); split($5, q, ":"); print a[1], a[2], q[2], $10, $NF }' \
    "/proc/$2/net/udp" | while read -r hexaddr hexport rxq inode n; do
    owner=$(find /proc/[0-9]*/fd -lname "socket:\[$inode\]" 2>/dev/null | head -1 | cut -d/ -f3)
    echo "host $1: UDP socket $hexaddr:$((16#$hexport)) dropped $n datagram(s), $((16#$rxq)) B queued" \
      "(owner: $(cat /proc/$owner/comm 2>/dev/null || echo gone))"
  done
}
udp_err_a0=$(udp_errors "$NS_A")
udp_err_b0=$(udp_errors "$NS_B")
MON_HOST=B
[ "$MODE" = standby ] && MON_HOST=A
start $MON_HOST monitor --duration $((SECS + 2)) --settle 8 --summary "$OUT/monitor.json" \
  --events "$OUT/events.log" --csv "$OUT/timeseries.csv"
start B path_planner
if [ "$MODE" = standby ]; then
  start B mpc_guidance --instance a --strength 10
  # The standby on A: A's DDS settings (any A overlay: they are the host's), its own identity.
  cp "$OUT/A/tracking_loop.yaml" "$OUT/A/mpc_guidance.yaml"
  KEY=mpc_guidance.b start A mpc_guidance --instance b --strength 5 \
    --set dds.security.identity=mpc_guidance.b
else
  start B mpc_guidance
fi
start A estimator
start A tracking_loop
start A sensor_acquisition --udp-port $PORT
sleep 2  # discovery across the veth and the transient-local slow topics
start A kite_sim --udp-port $PORT
T_SIM=$(date +%s.%N)
sleep 3
LINK_DOWN_S=-1
if [ "$MODE" = standby ]; then
  # B's link goes down at half the flight (sim time ~ wall time since kite_sim started).
  sleep "$(python3 -c "import time; print(max(0.0, $T_SIM + $SECS / 2 - time.time()))")"
  LINK_DOWN_S=$(python3 -c "import time; print(round(time.time() - $T_SIM, 3))")
  inB "$IP" link set vethB down
  echo "host B link down at $LINK_DOWN_S s after the simulator started"
fi
# The rendered lists hold 127.0.0.1 on every host (render.py: the sensor link and local
# tools); each namespace has its own loopback, unreachable from the other.
check_ns "host A" "$NS_A" "$ADDR_A,127.0.0.1"
check_ns "host B" "$NS_B" "$ADDR_B,127.0.0.1"
udp_in_b0=$(awk '/^Udp: [0-9]/ { print $2 }' /proc/$NS_B/net/snmp)
# Fly until the monitor ends; any other process ending early fails the run.
end=$(( $(date +%s) + SECS + 10 ))
while kill -0 "${PID_OF[monitor]}" 2>/dev/null && [ "$(date +%s)" -lt $end ]; do
  { drops_report A "$NS_A"; drops_report B "$NS_B"; } > "$OUT/drops.new" && mv "$OUT/drops.new" "$OUT/drops.txt"
  sleep 0.5
done
CONTROL="${SERVICES_A/monitor/} path_planner mpc_guidance"
[ "$MODE" = standby ] && CONTROL="$CONTROL mpc_guidance.b"
for s in $CONTROL; do
  kill -0 "${PID_OF[$s]}" 2>/dev/null || die "$s ended early: $(tail -3 "$OUT/$s.log")"
done
for s in $CONTROL; do kill -TERM "${PID_OF[$s]}" 2>/dev/null; done
for s in $CONTROL monitor; do
  wait "${PID_OF[$s]}"; rc=$?
  [ $rc -eq 0 ] || die "$s exit $rc: $(tail -3 "$OUT/$s.log")"
done
udp_in_b=$(awk '/^Udp: [0-9]/ { print $2 }' /proc/$NS_B/net/snmp)
udp_err_a=$(( $(udp_errors "$NS_A") - udp_err_a0 ))
udp_err_b=$(( $(udp_errors "$NS_B") - udp_err_b0 ))
udp_err=$((udp_err_a + udp_err_b))
echo "UDP InErrors: host A $udp_err_a, host B $udp_err_b (DDS domain $DOMAIN: ports from $((7400 + 250 * DOMAIN)); sensor link port $PORT)" >> "$OUT/drops.txt"
[ -n "$PROBE_PID" ] && wait "$PROBE_PID"  # it ends by itself (it writes its log then)
[ -s "$OUT/monitor.json" ] || { die "no monitor summary"; exit 1; }
grep -h "warn" "$OUT"/*.log | grep -i "refused" | sort -u | head -3
python3 - "$OUT/monitor.json" "$SECS" "$((udp_in_b - udp_in_b0))" "$OUT/events.log" "$udp_err" \
  "$OUT/probe.log" "$OUT/drops.txt" "$MODE" "$LINK_DOWN_S" "$OUT/timeseries.csv" <<'PY' || fail=1
import csv, json, math, os, sys
m = json.load(open(sys.argv[1]))
secs, udp_in, udp_err = float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[5])
mode, link_down_s = sys.argv[8], float(sys.argv[9])
stalls = []  # ends of the probe's gaps over 5 ms (CLOCK_REALTIME ns), any CPU
if os.path.exists(sys.argv[6]):
    for line in open(sys.argv[6]):
        t, _cpu, us = line.split()
        if float(us) > 5000.0:
            stalls.append(int(t))
print("monitor:", json.dumps({k: m.get(k) for k in ("crashed", "path_error_rms_rad", "min_elevation_rad",
      "azimuth_crossings", "latency_us", "deadline_missed", "steering_modes")}))
bad = []
if m.get("crashed", True): bad.append("kite crashed")
if not m.get("min_elevation_rad", -1) > 0: bad.append(f"min elevation {m.get('min_elevation_rad')}")
pe = m.get("path_error_rms_rad")
if pe is None or not math.isfinite(pe) or pe < 0: bad.append(f"path error {pe}")
xing = m.get("azimuth_crossings") or {}
if sum(xing.values()) < 2: bad.append(f"azimuth crossings {xing}: not flying figures")
modes = m.get("steering_modes") or {}
total = sum(modes.values())
if mode == "standby":
    # The hand-over to A's standby when B's link went down: steering from guidance after it.
    rows = []
    for r in csv.DictReader(open(sys.argv[10])):
        try:
            rows.append((float(r["t"]), int(float(r["mode"]))))
        except (KeyError, ValueError):
            pass
    t0 = rows[0][0] if rows else 0.0
    after = [md for t, md in rows if t - t0 >= link_down_s + 1.0]
    normal = sum(1 for md in after if md == 0)
    print(f"standby: link down at {link_down_s} s; after it + 1 s: {normal} of {len(after)} cycles "
          f"NORMAL, {sum(1 for md in after if md == 1)} FALLBACK, {sum(1 for md in after if md == 2)} FAULT")
    if len(after) < 100 * (secs / 2 - 3) * 0.8: bad.append(f"only {len(after)} rows after the link went down")
    if normal < 0.9 * max(1, len(after)):
        bad.append(f"{normal} of {len(after)} cycles NORMAL after B's link went down: A's standby MPC did not take over")
    if modes.get("fault", 0) != 0: bad.append(f"{modes.get('fault')} FAULT cycles")
    for b in bad: print("FAIL:", b)
    sys.exit(1 if bad else 0)
# Steering from the MPC plan (computed on B): all but the start-up and at most a few
# cycles of the whole flight.
if total < 50 * secs or modes.get("normal", 0) < 0.9 * total:
    bad.append(f"steering modes {modes}: the tracking loop on A did not follow guidance from B")
# Cross-host 100 Hz topics: the network path must add no missed deadline. Every miss of
# a reader on the other host must be explained, within one health period (0.5 s, the
# resolution of the counters) + slack, by a miss of the writer itself (it was late: its
# own schedule, e.g. a whole-machine stall of the VM, see docs/latency.md) or of the clock
# (sensor_acquisition's kite/measurement). An unexplained miss fails the test.
svc = m.get("services") or {}
cross = [("mpc_guidance", "kite/state", "estimator"),
         ("mpc_guidance", "steering/command", "tracking_loop"),
         ("tracking_loop", "guidance/heading_command", "mpc_guidance")]
ev = []
for line in open(sys.argv[4]):
    w = line.split()
    if len(w) >= 5 and w[1] == "deadline":
        ev.append((int(w[0]), w[2], w[3], int(w[4])))
def grew(service, topic):
    out, last = [], 0
    for t, s, tp, n in ev:
        if s == service and tp == topic:
            out += [t] * (n - last)
            last = n
    return out
seen = {}
for reader, topic, writer in cross:
    d = (svc.get(reader) or {}).get("deadlines")
    if d is None or d.get(topic) is None:
        bad.append(f"{reader} never reported its deadline counter for {topic} on system/health")
        continue
    own = grew(writer, topic) + grew("sensor_acquisition", "kite/measurement")
    late = [t for t in grew(reader, topic) if not any(abs(t - o) <= 1.2e9 for o in own)]
    # The counter grew within a health period (0.5 s) after the miss: a stall of the
    # machine in the 1.2 s before the report explains it.
    unexplained = [t for t in late if not any(0 <= t - s <= 1.2e9 for s in stalls)]
    seen[f"{reader}<-{writer}:{topic}"] = {"reader": d[topic], "writer_or_clock": len(own),
                                           "machine_stall": len(late) - len(unexplained),
                                           "unexplained": len(unexplained)}
    if unexplained:
        bad.append(f"{reader}: {len(unexplained)} missed deadline(s) on cross-host topic {topic} "
                   "without a late writer or clock: the network path lost or delayed samples")
print("cross-host deadline misses:", json.dumps(seen))
print(f"probe stalls over 5 ms: {len(stalls)}; UDP datagrams dropped (InErrors, A and B): {udp_err}")
if udp_err != 0:
    bad.append(f"{udp_err} UDP datagrams dropped in the namespaces: the network path lost samples")
    print(open(sys.argv[7]).read(), end="")
# kite/state, steering/command to B and heading commands from B: >= 2 samples per cycle
# crossed into B's namespace by UDP.
print(f"host B UDP datagrams received during the flight: {udp_in}")
if udp_in < 2 * 100 * secs * 0.8: bad.append(f"B received only {udp_in} UDP datagrams: samples did not cross the veth")
for b in bad: print("FAIL:", b)
sys.exit(1 if bad else 0)
PY
if [ $fail -ne 0 ]; then
  for s in $SERVICES_A $SERVICES_B; do echo "--- $s.log (tail)"; tail -5 "$OUT/$s.log"; done
  echo "--- events"; grep -v " mode NORMAL" "$OUT/events.log" | head -20
  [ -n "${KITE_MH_KEEP:-}" ] && mkdir -p "$KITE_MH_KEEP" && cp "$OUT"/*.log "$OUT"/*.json "$KITE_MH_KEEP"/ 2>/dev/null
fi
[ $fail -eq 0 ] && echo "PASS (two-host system, $SECS s)"
exit $fail
