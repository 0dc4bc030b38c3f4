#!/bin/sh
# discovery_server_test.sh BIN_DIR SOURCE_DIR  (run inside run_in_netns.sh)
#
# Discovery-server mode: `fastdds discovery` with the project's server profile
# (deploy/dds/kite_loopback.xml, 127.0.0.1:11811), writer and reader as its clients
# (DdsSettings::discovery_server). Passes if the reader gets the samples and no UDP
# socket in the namespace (server included) is bound outside 127.0.0.1.
set -u
BIN=$1
SRC=$2
OUT=$(mktemp -d)
trap 'kill $DS 2>/dev/null; rm -rf "$OUT"' EXIT
cd "$OUT"
fastdds discovery -x "kite_discovery_server@$SRC/deploy/dds/kite_loopback.xml" > ds.out 2>&1 &
DS=$!
sleep 1
"$BIN/dds_test_reader" --domain 31 --discovery-server 11811 --linger-ms 300 --timeout-ms 15000 > r.out &
R=$!
sleep 0.3
"$BIN/dds_test_writer" --domain 31 --discovery-server 11811 --count 200 > w.out
wrc=$?
# Every UDP socket of the namespace while all three are alive.
socks=$(awk 'NR > 1 { print $2 }' /proc/net/udp | cut -d: -f1 | sort -u)
wait $R
rrc=$?
cat ds.out | head -6
echo "writer: $(tr '\n' ' ' < w.out)"
echo "reader: $(tr '\n' ' ' < r.out)"
echo "namespace UDP local addresses (hex): $socks"
fail=0
[ $wrc -eq 0 ] || { echo "FAIL: writer exit $wrc"; fail=1; }
[ $rrc -eq 0 ] || { echo "FAIL: reader exit $rrc"; fail=1; }
received=$(sed -n 's/^received=//p' r.out)
[ "${received:-0}" -ge 150 ] || { echo "FAIL: received ${received:-none} of 200"; fail=1; }
grep -q '^socket_check=ok' r.out || { echo "FAIL: reader socket check"; fail=1; }
# 0100007F is 127.0.0.1 as /proc/net/udp prints it.
for a in $socks; do
  [ "$a" = "0100007F" ] || { echo "FAIL: a socket is bound to $a (hex), not 127.0.0.1"; fail=1; }
done
[ -z "$(awk 'NR > 1' /proc/net/udp6)" ] || { echo "FAIL: udp6 sockets present"; fail=1; }
[ $fail -eq 0 ] && echo "PASS"
exit $fail
