#!/bin/bash
# two_hosts.sh CASE BIN_DIR SOURCE_DIR
#
# Two ground-station "hosts" on one machine: network namespaces A and B joined by a veth
# pair (A: vethA 10.231.0.1/30, B: vethB 10.231.0.2/30, a test subnet that exists only
# inside these namespaces). Everything lives inside an outer `unshare -n` namespace made
# here, so no packet can reach the real network or another test; the holders of A and B
# are killed by a trap on any exit, which removes the namespaces and the veth pair with
# them. Multicast is switched off on both veth ends. Bounded by `timeout`.
#
# CASE:
#   initial_peers       writer on A, reader on B, simple discovery by unicast initial
#                       peers; both with allowed addresses = the two host addresses.
#   initial_peers_loopback  the same with 127.0.0.1 in both lists (as render.py deploys it):
#                       sockets on the host address and loopback only.
#   excluded_whitelist  the reader's whitelist excludes its own veth address
#                       (127.0.0.1,10.231.0.1): nothing arrives, the writer never matches,
#                       B binds nothing on the veth; plus 0.0.0.0 is refused up front.
#   link_failover       the veth goes down for 4 s (> 3 s lease) mid-stream: a gap of
#                       ~400 samples, deadline misses, then rediscovery and resumption.
#   discovery_server    lists with 127.0.0.1 as deployed; server on A (deploy/discovery/kite-discovery-server on
#                       10.231.0.1:11811), writer on A and reader on B as its clients.
#   initial_peers_secured  initial_peers_loopback with DDS Security: a keystore
#                       (kite-keystore init --test-identity dds_test_writer/_reader) and
#                       both programs given --keystore (tests/dds/net_args.hpp).
# Checks: exit codes, samples, deadline misses explained by late samples (tests/dds
# logic), the participant's own socket check, and from outside every UDP socket of each
# namespace (/proc/<pid>/net/udp) on that host's allowed addresses, no udp6; B's UDP
# InDatagrams >= the samples (they crossed the veth, not the shared /dev/shm).
# Prints `latency_p50_us=... latency_p99_us=...` of the cross-namespace one-way latency.
set -u
CASE=$1
BIN=$2
SRC=$3
# The keystore (two EC CAs, two identities, signed documents) takes seconds on a loaded machine.
[ "$CASE" = initial_peers_secured ] && export KITE_MH_TIMEOUT=${KITE_MH_TIMEOUT:-100}
. "$(dirname "$(readlink -f "$0")")/netns_pair.sh"

# The deadline logic of tests/dds/two_process_test.cpp: every miss while streaming must be
# explained by a late sample; all punctual -> exactly no miss, no gap.
check_stream() {
  local r=$1 count=$2 min=$3
  local rec gaps missed jit late
  rec=$(kv received "$r"); gaps=$(kv seq_gaps "$r")
  missed=$(kv missed_deadlines_while_streaming "$r"); jit=$(kv jitter_events "$r")
  [ "${rec:-0}" -ge "$min" ] || die "received ${rec:-none} of $count (want >= $min)"
  [ "${missed:-1}" -le "${jit:-0}" ] || die "missed deadlines $missed > late-sample events $jit"
  if [ "${jit:-1}" -eq 0 ]; then
    [ "$missed" -eq 0 ] && [ "$gaps" -eq 0 ] && [ "$rec" -eq "$count" ] ||
      die "all samples punctual but missed=$missed gaps=$gaps received=$rec/$count"
  fi
  grep -q '^socket_check=ok' "$r" || die "reader socket check: $(kv socket_check "$r")"
}

ALLOWED="$ADDR_A,$ADDR_B"
# The deployed form (deploy/hosts/render.py): 127.0.0.1 plus all host addresses, the same
# list on both hosts (loopback for the sensor link and local tools).
LOOP=""
SEC=()
if [ "$CASE" = initial_peers_secured ]; then
  python3 "$SRC/deploy/security/kite-keystore" init "$OUT/keystore" --bin "$BIN" \
    --test-identity dds_test_writer --test-identity dds_test_reader >/dev/null ||
    { echo "FAIL: kite-keystore init"; exit 1; }
  SEC=(--keystore "$OUT/keystore")
  CASE=initial_peers_loopback
fi
if [ "$CASE" = initial_peers_loopback ] || [ "$CASE" = discovery_server ]; then
  ALLOWED="127.0.0.1,$ALLOWED"
  LOOP=",127.0.0.1"
  [ "$CASE" = initial_peers_loopback ] && CASE=initial_peers
fi
DOMAIN=$((40 + RANDOM % 150))
COUNT=500
case "$CASE" in
  initial_peers | discovery_server)
    NET_A=(--allowed "$ALLOWED" "${SEC[@]}")
    NET_B=(--allowed "$ALLOWED" "${SEC[@]}")
    if [ "$CASE" = discovery_server ]; then
      TMPDIR="$OUT" inA "$SRC/deploy/discovery/kite-discovery-server" --listen $ADDR_A --port 11811 --id 0 \
        --allowed "$ALLOWED" > "$OUT/ds.out" 2>&1 &
      DS=$!
      PIDS="$PIDS $DS"
      sleep 1
      NET_A+=(--discovery-server $ADDR_A:11811)
      NET_B+=(--discovery-server $ADDR_A:11811)
    fi
    inB "$BIN/dds_test_reader" --domain $DOMAIN "${NET_B[@]}" --rt-priority 20 --linger-ms 400 \
      --timeout-ms 30000 > "$OUT/r.out" 2> "$OUT/r.err" &
    R=$!
    PIDS="$PIDS $R"
    U=""
    if [ ${#SEC[@]} -gt 0 ]; then  # negative control: a reader without credentials on B
      inB "$BIN/dds_test_reader" --domain $DOMAIN --allowed "$ALLOWED" --timeout-ms 12000 \
        > "$OUT/u.out" 2> "$OUT/u.err" &
      U=$!
      PIDS="$PIDS $U"
    fi
    sleep 0.3
    inA "$BIN/dds_test_writer" --domain $DOMAIN "${NET_A[@]}" --rt-priority 20 --count $COUNT \
      --wait-match-ms 10000 > "$OUT/w.out" 2> "$OUT/w.err" &
    W=$!
    PIDS="$PIDS $W"
    # Sockets of both namespaces while everything is alive (after matching).
    for _ in $(seq 200); do grep -q '^matched=1' "$OUT/w.out" && break; sleep 0.05; done
    sleep 0.5
    check_ns "host A" "$NS_A" "$ADDR_A$LOOP"
    check_ns "host B" "$NS_B" "$ADDR_B$LOOP"
    wait $W; wrc=$?
    wait $R; rrc=$?
    # Did the samples cross the veth (UDP) or take SHM (shared /dev/shm)? B's UDP counters.
    # (/dev/shm is shared by the namespaces; the test must exercise the network path.)
    indg=$(awk '/^Udp: [0-9]/ { print $2 }' /proc/$NS_B/net/snmp)
    echo "host B UDP InDatagrams: $indg"
    [ "${indg:-0}" -ge $((COUNT * 9 / 10)) ] || die "B received $indg UDP datagrams: samples did not cross the veth"
    [ "$CASE" = discovery_server ] && { head -5 "$OUT/ds.out"; }
    echo "writer: $(tr '\n' ' ' < "$OUT/w.out") $(head -3 "$OUT/w.err")"
    echo "reader: $(tr '\n' ' ' < "$OUT/r.out") $(head -5 "$OUT/r.err")"
    [ $wrc -eq 0 ] || die "writer exit $wrc"
    [ $rrc -eq 0 ] || die "reader exit $rrc"
    grep -q '^socket_check=ok' "$OUT/w.out" || die "writer socket check"
    check_stream "$OUT/r.out" $COUNT $((COUNT * 9 / 10))
    if [ -n "$U" ]; then
      wait $U
      echo "reader without credentials: $(tr '\n' ' ' < "$OUT/u.out" | cut -c1-200)"
      grep -q '^writer_matched=1' "$OUT/u.out" && die "a reader without credentials matched the secured writer"
      grep -q '^received=0$' "$OUT/u.out" || die "the reader without credentials did not report received=0"
    fi
    ;;
  excluded_whitelist)
    # Refused before any entity: 0.0.0.0 in the list.
    inA "$BIN/dds_test_writer" --domain $DOMAIN --allowed 0.0.0.0 --count 1 > "$OUT/z.out" 2>&1
    zrc=$?
    echo "0.0.0.0: exit $zrc: $(head -2 "$OUT/z.out" | tr '\n' ' ')"
    [ $zrc -ne 0 ] || die "allowed 0.0.0.0 accepted"
    grep -q "0.0.0.0" "$OUT/z.out" || die "refusal does not name 0.0.0.0"
    # B's whitelist lacks its own veth address: it may only bind loopback.
    inB "$BIN/dds_test_reader" --domain $DOMAIN --allowed "127.0.0.1,$ADDR_A" --linger-ms 300 \
      --timeout-ms 5000 > "$OUT/r.out" 2> "$OUT/r.err" &
    R=$!
    PIDS="$PIDS $R"
    sleep 0.3
    inA "$BIN/dds_test_writer" --domain $DOMAIN --allowed "$ALLOWED" --count 100 \
      --wait-match-ms 4000 > "$OUT/w.out" 2> "$OUT/w.err" &
    W=$!
    PIDS="$PIDS $W"
    sleep 2
    check_ns "host A" "$NS_A" "$ADDR_A"
    check_ns "host B" "$NS_B" "127.0.0.1"
    wait $W; wrc=$?
    wait $R; rrc=$?
    echo "writer: exit $wrc $(tr '\n' ' ' < "$OUT/w.out") $(head -2 "$OUT/w.err")"
    echo "reader: exit $rrc $(tr '\n' ' ' < "$OUT/r.out")"
    [ $wrc -eq 3 ] || die "writer exit $wrc, expected 3 (no reader matched)"
    [ $rrc -eq 0 ] || die "reader exit $rrc"
    [ "$(kv received "$OUT/r.out")" = "0" ] || die "reader on the excluded host received samples"
    ;;
  link_failover)
    # The network between the hosts fails for longer than the participant lease (3 s):
    # the reader's deadline fires, the participants drop each other, and when the link
    # comes back the initial-peer announcements rediscover them and the stream resumes.
    OUTAGE=4
    inB "$BIN/dds_test_reader" --domain $DOMAIN --allowed "$ALLOWED" --linger-ms 6000 \
      --timeout-ms 30000 > "$OUT/r.out" 2> "$OUT/r.err" &
    R=$!
    PIDS="$PIDS $R"
    sleep 0.3
    inA "$BIN/dds_test_writer" --domain $DOMAIN --allowed "$ALLOWED" --count 1000 \
      --wait-match-ms 10000 > "$OUT/w.out" 2> "$OUT/w.err" &
    W=$!
    PIDS="$PIDS $W"
    for _ in $(seq 200); do grep -q '^matched=1' "$OUT/w.out" && break; sleep 0.05; done
    sleep 1.5
    inA "$IP" link set vethA down
    sleep $OUTAGE
    inA "$IP" link set vethA up
    wait $W; wrc=$?
    wait $R; rrc=$?
    echo "writer: $(tr '\n' ' ' < "$OUT/w.out")"
    echo "reader: $(tr '\n' ' ' < "$OUT/r.out")"
    grep '^gap' "$OUT/r.err" | head -5
    [ $wrc -eq 0 ] || die "writer exit $wrc"
    [ $rrc -eq 0 ] || die "reader exit $rrc"
    # The outage gap: "gap: after seq X got Y, Z ms after the previous sample".
    read -r x y ms <<<"$(sed -n 's/^gap: after seq \([0-9]*\) got \([0-9]*\), \([0-9.]*\) ms.*/\1 \2 \3/p' \
      "$OUT/r.err" | sort -k3 -n -r | head -1)"
    rec=$(kv received "$OUT/r.out")
    if [ -z "${x:-}" ]; then
      die "no gap seen across a ${OUTAGE} s link outage"
    else
      echo "outage gap: seq $x -> $y, ${ms} ms; recovery after link up: $(echo "$ms $OUTAGE" | awk '{ printf "%.0f", $1 - $2 * 1000 }') ms (upper bound)"
      [ $((y - x)) -ge $((OUTAGE * 100 - 50)) ] || die "gap of $((y - x)) samples, expected about $((OUTAGE * 100))"
      [ $((rec - x - 1)) -ge 100 ] || die "only $((rec - x - 1)) samples after the outage: stream did not resume"
    fi
    [ "$(kv missed_deadlines_total "$OUT/r.out")" -ge 1 ] || die "no deadline miss during the outage"
    ;;
  *)
    echo "unknown case $CASE"
    exit 2
    ;;
esac
[ $fail -eq 0 ] && echo "PASS ($CASE)"
exit $fail
