#!/bin/bash
# A secured flight under attack (docs/security.md). Inside a network namespace:
#   tests/netns/run_in_netns.sh tests/security/secured_flight_test.sh BUILD/bin SOURCE_DIR [SECONDS] [--insecure]
# - a rogue participant WITHOUT credentials (security_probe rogue: the factory with
#   dds.security.enabled = false) writes steering/command, guidance/heading_command and
#   kite/measurement at 100 Hz during the whole flight: it must match 0 readers, the
#   flight completes uncrashed and the monitor names no unexpected writer of ours;
# - a participant with a valid identity (monitor) that may not publish steering/command
#   cannot create that writer (exit 3 of security_probe write);
# - tcpdump on lo during the flight: no kite/state theta value received by a secured
#   subscriber (security_probe dump-state) appears in plain text in the capture.
# With --insecure the same flight flies with kite-run --insecure: the rogue then matches
# readers and the capture holds the values in plain text (the checks fail: the test can).
set -u
BIN=$1
SRC=$2
SECONDS_FLIGHT=${3:-25}
MODE=${4:-}
T=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$T"' EXIT
fail=0
DOMAIN=$((RANDOM % 150 + 20))
KS="$T/keystore"
python3 "$SRC/deploy/security/kite-keystore" init "$KS" --bin "$BIN" --test-identity security_probe \
  >/dev/null || { echo "FAIL: keystore init"; exit 1; }

tcpdump -i lo -w "$T/lo.pcap" -U udp >/dev/null 2>"$T/tcpdump.err" &
TCPDUMP=$!
sleep 1
"$BIN/security_probe" rogue --domain $DOMAIN --seconds $((SECONDS_FLIGHT + 4)) >"$T/rogue.out" 2>&1 &
ROGUE=$!
"$BIN/security_probe" dump-state --domain $DOMAIN --seconds $((SECONDS_FLIGHT + 2)) --keystore "$KS" \
  --identity security_probe >"$T/theta.hex" 2>"$T/dump.err" &
DUMP=$!
(sleep 8; "$BIN/security_probe" write --domain $DOMAIN --seconds 3 --keystore "$KS" --identity monitor \
  --topic steering/command >"$T/denied.out" 2>&1; echo $? >"$T/denied.rc") &
DENIED=$!

RUN_ARGS=(--duration "$SECONDS_FLIGHT" --domain-id $DOMAIN --out "$T/run" --bin "$BIN" --quiet)
if [ "$MODE" = "--insecure" ]; then RUN_ARGS+=(--insecure); else RUN_ARGS+=(--keystore "$KS"); fi
python3 "$SRC/deploy/kite-run" "${RUN_ARGS[@]}"
echo "kite-run exit $?"
wait $ROGUE $DUMP $DENIED
kill $TCPDUMP
wait $TCPDUMP 2>/dev/null

S="$T/run/summary.json"
python3 - "$S" "$T" <<'PY' || fail=1
import json, sys
s = json.load(open(sys.argv[1])); t = sys.argv[2]
bad = []
sec = s.get("security", {})
print(f"security {sec.get('enabled')} completed {s['completed']} crashed {s['crashed']} "
      f"path error rms {s['path_error_rms_rad']} max {s['path_error_max_rad']} "
      f"latency {s['latency_us']} alarms {s.get('security_alarms', {}).get('unexpected_writers')}")
if not s["completed"] or s["crashed"]:
    bad.append("flight not completed or crashed")
# Normal spread of this scenario's path error (docs/security.md, unattacked runs).
if s["path_error_rms_rad"] is None or s["path_error_rms_rad"] > 0.15:
    bad.append(f"path error rms {s['path_error_rms_rad']} above 0.15 rad")
alarms = s.get("security_alarms", {})
print(f"monitor: writers seen {alarms.get('writers_seen')}, unexpected {alarms.get('unexpected_writers')}, "
      f"authentication failures {alarms.get('authentication_failures')}, security errors "
      f"{alarms.get('security_errors')}")
if sec.get("enabled") and alarms.get("unexpected_writers") != 0:
    bad.append(f"the monitor named unexpected writers among our own services: {alarms.get('alarms')}")
# Each service's own DiscoveryWatch on system/health ("security (issue 13)" block): on, and no
# unexpected writer among our own; with --insecure the rogue's 3 writers show up there.
svcs = s.get("services", {})
for n in ("kite_sim", "sensor_acquisition", "estimator", "tracking_loop", "path_planner",
          "mpc_guidance"):
    h = (svcs.get(n) or {}).get("security")
    if h is None:
        bad.append(f"{n}: no security block in its system/health reports")
        continue
    print(f"{n} system/health security: {h}")
    if bool(h.get("enabled")) != bool(sec.get("enabled")):
        bad.append(f"{n}: system/health says security_enabled {h.get('enabled')}")
    if sec.get("enabled") and h.get("unexpected_writers") != 0:
        bad.append(f"{n}: {h.get('unexpected_writers')} unexpected writers on system/health")
rogue = open(f"{t}/rogue.out").read()
print("rogue:", rogue.strip().splitlines()[-1] if rogue.strip() else "(no output)")
if "matched_readers steering/command=0 guidance/heading_command=0 kite/measurement=0" not in rogue:
    bad.append("the rogue matched a reader")
rc = open(f"{t}/denied.rc").read().strip()
print("monitor identity writing steering/command: exit", rc)
if rc != "3":
    bad.append(f"a writer without the permission was created (exit {rc})")
for b in bad:
    print("FAIL:", b)
sys.exit(1 if bad else 0)
PY
python3 - "$T/lo.pcap" "$T/theta.hex" <<'PY' || fail=1
import sys
cap = open(sys.argv[1], "rb").read()
vals = [bytes.fromhex(l.strip()) for l in open(sys.argv[2]) if len(l.strip()) == 16]
vals = [v for v in dict.fromkeys(vals) if v != bytes(8)]
hits = sum(1 for v in vals if v in cap)
print(f"capture {len(cap)} bytes, {len(vals)} distinct kite/state theta values, {hits} in plain text")
if len(vals) < 100:
    print("FAIL: fewer than 100 kite/state samples reached the secured subscriber"); sys.exit(1)
if hits:
    print("FAIL: kite/state values in plain text on lo"); sys.exit(1)
PY
[ $fail -eq 0 ] && echo "secured_flight_test: passed"
exit $fail
