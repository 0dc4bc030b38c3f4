#!/bin/bash
# two_hosts_record.sh BIN_DIR SOURCE_DIR
#
# kite-recorder and kite-replay under a multi-host config: two "hosts" (network namespaces
# A 10.231.0.1 and B 10.231.0.2 joined by a veth, inside an outer unshare -n:
# tests/multihost/netns_pair.sh), host map tests/replay/two_hosts_map.yaml rendered by
# deploy/hosts/render.py into each program's `dds` overlay (allowed addresses = loopback +
# both hosts, initial peers). kite-replay on A publishes tests/golden/flight.mcap (every
# topic, rate 2), kite-recorder on B records it. Passes when both exit 0, the recording on
# B holds every message of every reliable topic and >= 98 % of each best-effort one, the
# samples crossed the veth (B's UDP InDatagrams; /dev/shm is shared by the namespaces),
# and every UDP socket of each namespace is on its host's address or loopback.
# Exit 77 (skipped) when a binary or the golden recording is missing.
set -u
BIN=$1
SRC=$2
MAP="$SRC/tests/replay/two_hosts_map.yaml"
IN="$SRC/tests/golden/flight.mcap"
if [ "${KITE_MH_INNER:-}" != "1" ]; then
  for x in kite-recorder kite-replay kite-mcap; do
    [ -x "$BIN/$x" ] || { echo "SKIP: $BIN/$x not built"; exit 77; }
  done
  [ -f "$IN" ] || { echo "SKIP: $IN missing"; exit 77; }
fi
export KITE_MH_TIMEOUT=80  # + the keystore (kite-keystore init)
. "$SRC/tests/multihost/netns_pair.sh"

# Secured (docs/security.md): one keystore for the map, each host gets only its own keys.
python3 "$SRC/deploy/security/kite-keystore" init "$OUT/keystore" --bin "$BIN" --hosts "$MAP" >/dev/null ||
  { echo "FAIL: kite-keystore init"; exit 1; }
for h in A B; do
  python3 "$SRC/deploy/hosts/render.py" "$MAP" $h --out-dir "$OUT/$h" --keystore "$OUT/keystore/hosts/$h" ||
    { echo "FAIL: render $h"; exit 1; }
done
DOMAIN=$((40 + RANDOM % 150))
CFG="--config $SRC/config/default.yaml --set dds.domain_id=$DOMAIN --log-level info"
# shellcheck disable=SC2086
nsenter -t "$NS_B" -n "$BIN/kite-recorder" $CFG --overlay "$OUT/B/recorder.yaml" \
  --out "$OUT/b.mcap" --flush-s 0.2 > "$OUT/recorder.log" 2>&1 &
REC=$!
PIDS="$PIDS $REC"
sleep 1
udp_in_b0=$(awk '/^Udp: [0-9]/ { print $2 }' /proc/$NS_B/net/snmp)
# shellcheck disable=SC2086
nsenter -t "$NS_A" -n "$BIN/kite-replay" "$IN" $CFG --overlay "$OUT/A/replay.yaml" \
  --rate 2 --wait-match-s 15 > "$OUT/replay.log" 2>&1 &
RP=$!
PIDS="$PIDS $RP"
sleep 2
check_ns "host A" "$NS_A" "$ADDR_A,127.0.0.1"
check_ns "host B" "$NS_B" "$ADDR_B,127.0.0.1"
wait $RP; rc=$?
[ $rc -eq 0 ] || die "kite-replay exit $rc: $(tail -3 "$OUT/replay.log")"
sleep 1
udp_in_b=$(awk '/^Udp: [0-9]/ { print $2 }' /proc/$NS_B/net/snmp)
kill -TERM $REC
wait $REC; rc=$?
[ $rc -eq 0 ] || die "kite-recorder exit $rc: $(tail -3 "$OUT/recorder.log")"
"$BIN/kite-mcap" info "$IN" --json > "$OUT/in.json" || die "kite-mcap info $IN"
"$BIN/kite-mcap" info "$OUT/b.mcap" --json > "$OUT/b.json" || die "kite-mcap info (recording on B)"
python3 - "$OUT/in.json" "$OUT/b.json" "$((udp_in_b - udp_in_b0))" <<'PY' || fail=1
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
udp = int(sys.argv[3])
count = lambda j: {c["topic"]: (c["messages"], c["metadata"].get("qos.reliability")) for c in j["channels"]}
ca, cb = count(a), count(b)
bad = []
for t, (n, rel) in sorted(ca.items()):
    got = cb.get(t, (0, None))[0]
    print(f"{t:28s} {rel:12s} published {n:6d} recorded on B {got:6d}")
    if rel == "reliable" and got != n: bad.append(f"{t}: {got} of {n} (reliable)")
    if got < 0.98 * n: bad.append(f"{t}: {got} of {n}")
print(f"host B UDP datagrams received: {udp}")
if udp < a["messages"] * 0.9: bad.append(f"B received only {udp} UDP datagrams for {a['messages']} messages: not over the veth")
for x in bad: print("FAIL:", x)
sys.exit(1 if bad else 0)
PY
if [ $fail -ne 0 ]; then
  echo "--- recorder.log"; tail -5 "$OUT/recorder.log"; echo "--- replay.log"; tail -5 "$OUT/replay.log"
fi
[ $fail -eq 0 ] && echo "PASS (recorder on B, replay on A)"
exit $fail
