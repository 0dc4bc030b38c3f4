# netns_pair.sh: sourced by the multi-host tests. Re-executes the calling script inside
# an outer `unshare -n` namespace under `timeout` (KITE_MH_TIMEOUT s, default 55), then
# builds two "hosts" in it: child namespaces (holder processes $NS_A, $NS_B) joined by a
# veth pair, vethA $ADDR_A/30 and vethB $ADDR_B/30, lo up, multicast off, carrier
# awaited. inA/inB CMD run CMD in a host; add background pids to $PIDS: the EXIT trap
# kills them all, which removes the namespaces and the veth pair; the PID namespace
# kills whatever is left when the script ends. $OUT is a scratch dir.
# Needs: the caller's "$0" and "$@" (re-exec), bash.
ADDR_A=10.231.0.1
ADDR_B=10.231.0.2
IP=$(command -v ip || echo /usr/sbin/ip)

if [ "${KITE_MH_INNER:-}" != "1" ]; then
  unset FASTRTPS_DEFAULT_PROFILES_FILE ROS_DISCOVERY_SERVER 2>/dev/null || true
  export SKIP_DEFAULT_XML_FILE=1 KITE_MH_INNER=1
  if [ "$(id -u)" -eq 0 ]; then UNSHARE="unshare -n"; else UNSHARE="unshare -r -n"; fi
  # Also a PID namespace (with its own /proc) whose init is this script: when it ends,
  # for whatever reason, the kernel kills every process still inside (discovery server
  # children, services), so nothing outlives the test. --kill-child: timeout's signal
  # to unshare reaches the script.
  exec timeout -k 5 "${KITE_MH_TIMEOUT:-55}" $UNSHARE -p --kill-child --mount-proc \
    /bin/bash "$(readlink -f "$0")" "$@"
fi

OUT=$(mktemp -d)
PIDS=""
cleanup() {
  for p in $PIDS; do kill -9 "$p" 2>/dev/null; done
  wait 2>/dev/null
  rm -rf "$OUT"
}
trap cleanup EXIT
trap 'exit 124' TERM INT
fail=0
die() { echo "FAIL: $*"; fail=1; }

"$IP" link set lo up
# A namespace holder: a process in a fresh child network namespace (nested in ours).
holder() {
  unshare -n sleep 120 </dev/null >/dev/null 2>&1 &
  local pid=$!
  PIDS="$PIDS $pid"
  local me
  me=$(readlink /proc/self/ns/net)
  for _ in $(seq 100); do
    [ "$(readlink /proc/$pid/ns/net 2>/dev/null)" != "$me" ] && break
    sleep 0.02
  done
  echo "$pid"
}
NS_A=$(holder)
NS_B=$(holder)
PIDS="$NS_A $NS_B"
inA() { nsenter -t "$NS_A" -n "$@"; }
inB() { nsenter -t "$NS_B" -n "$@"; }

"$IP" link add vethA type veth peer name vethB || { echo "FAIL: veth"; exit 1; }
"$IP" link set vethA netns "$NS_A"
"$IP" link set vethB netns "$NS_B"
inA "$IP" link set lo up
inB "$IP" link set lo up
inA "$IP" addr add $ADDR_A/30 dev vethA
inB "$IP" addr add $ADDR_B/30 dev vethB
inA "$IP" link set vethA multicast off up
inB "$IP" link set vethB multicast off up
# Participants read the whitelist once: both ends must be up with carrier first.
for _ in $(seq 100); do
  inA "$IP" -o link show vethA | grep -q LOWER_UP && inB "$IP" -o link show vethB | grep -q LOWER_UP &&
    break
  sleep 0.05
done
inB "$IP" -o link show vethB | grep -q LOWER_UP || { echo "FAIL: veth has no carrier"; exit 1; }

# /proc/net/udp prints addresses as little-endian hex.
hexip() { IFS=. read -r a b c d <<<"$1"; printf '%02X%02X%02X%02X' "$d" "$c" "$b" "$a"; }
# check_ns NAME PID ALLOWED_CSV: every UDP socket of PID's namespace on an allowed address.
check_ns() {
  local name=$1 pid=$2 allowed=$3 ok hx a
  local socks
  socks=$(awk 'NR > 1 { print $2 }' /proc/$pid/net/udp | cut -d: -f1 | sort -u)
  echo "$name UDP local addresses (hex): $(echo $socks)"
  for hx in $socks; do
    ok=0
    for a in ${allowed//,/ }; do [ "$hx" = "$(hexip $a)" ] && ok=1; done
    [ $ok -eq 1 ] || die "$name: a UDP socket is bound to $hx (hex), not in $allowed"
  done
  [ -z "$(awk 'NR > 1' /proc/$pid/net/udp6)" ] || die "$name: udp6 sockets present"
}
kv() { sed -n "s/^$1=//p" "$2" | tail -1; }
