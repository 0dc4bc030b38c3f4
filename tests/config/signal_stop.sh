#!/usr/bin/env bash
# signal_stop.sh PROBE SIGNAL: starts the probe service, waits until it is active, sends
# SIGNAL and checks a clean stop: exit code 0, deactivate() called.
set -uo pipefail
probe=$1
sig=$2
log=$(mktemp)
trap 'rm -f "$log"' EXIT
"$probe" >"$log" 2>&1 &
pid=$!
for _ in $(seq 1 200); do
  grep -q "probe active" "$log" && break
  sleep 0.05
done
if ! grep -q "probe active" "$log"; then
  echo "FAIL: probe never became active"; cat "$log"; kill -9 "$pid" 2>/dev/null; exit 1
fi
kill -s "$sig" "$pid"
wait "$pid"
rc=$?
if [ "$rc" != 0 ] || ! grep -q "stop requested" "$log" || ! grep -q "probe deactivated" "$log"; then
  echo "FAIL: exit $rc after SIG$sig"; cat "$log"; exit 1
fi
echo "PASS: SIG$sig -> clean stop, exit 0"
