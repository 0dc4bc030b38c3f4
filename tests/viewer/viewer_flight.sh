#!/bin/sh
# viewer_flight.sh SOURCE_DIR BIN_DIR ARTIFACT_DIR  (inside a network namespace:
# tests/netns/run_in_netns.sh; CTest viewer_flight)
#
# One flight with kite-run --viewer --record, and during it:
#  - a Foxglove client (@foxglove/ws-protocol) records kite/state and steering/command,
#    decoded with the advertised schema (@foxglove/omgidl-serialization); afterwards the
#    same messages are looked up in the flight's recording: bytes, values, stamps, rates;
#  - headless Chromium loads the operator page: the kite marker moves, the mode table
#    shows NORMAL, >= 20 updates/s, no console errors; screenshot ARTIFACT_DIR/operator-page.png;
#  - bad input (malformed frame, unknown channel id, paths outside the assets, oversized
#    messages, garbage HTTP) while a good client keeps receiving.
# Exit 77 (skip) when node_modules or chromium are missing (deploy/setup.sh installs them).
set -u
src=$1
bin=$2
art=$3
nd="$src/tests/node"
for p in @foxglove/ws-protocol @foxglove/omgidl-serialization @mcap/core ws puppeteer-core; do
  [ -d "$nd/node_modules/$p" ] || { echo "skip: $nd/node_modules/$p missing (deploy/setup.sh)"; exit 77; }
done
[ -x "${CHROMIUM:-/usr/bin/chromium}" ] || { echo "skip: chromium missing (deploy/setup.sh)"; exit 77; }
[ -x "$bin/kite-viewer" ] || { echo "skip: kite-viewer not built"; exit 77; }
rm -rf "$art"
mkdir -p "$art"
url=http://127.0.0.1:8765/
ws=ws://127.0.0.1:8765

# viewer.stall_timeout_s=30: on a machine loaded far beyond its two cores (load 27 seen) the
# headless browser may not read for over 5 s and would be closed as stalled, by design;
# the stall rule is tested by viewer_load, this test checks what the page shows.
python3 "$src/deploy/kite-run" --bin "$bin" --duration 60 --out "$art/run" --record "$art/flight.mcap" \
  --viewer --set viewer.stall_timeout_s=30 --quiet > "$art/kite-run.txt" 2>&1 &
run=$!
up=0
for _ in $(seq 1 100); do
  if curl -s -o /dev/null "$url"; then up=1; break; fi
  sleep 0.2
done
[ "$up" = 1 ] || { echo "FAIL: the viewer never answered on $url"; cat "$art/kite-run.txt"; wait $run; exit 1; }
cd "$nd" || exit 1
# The browser first: it starts slowly on a loaded machine, then waits for NORMAL itself.
node check_viewer_page.mjs "$url" "$art/operator-page.png" 6 > "$art/page.txt" 2>&1 &
page=$!
sleep 8  # the kite in the air, the estimator converged, steering NORMAL
node check_viewer.mjs record "$ws" 14 "$art/received.json" > "$art/record.txt" 2>&1 &
rec=$!
sleep 1
node check_viewer.mjs bad "$ws" > "$art/bad.txt" 2>&1
bad_rc=$?
wait $rec
rec_rc=$?
wait $page
page_rc=$?
wait $run
run_rc=$?
node check_viewer.mjs compare "$art/received.json" "$art/flight.mcap" > "$art/compare.txt" 2>&1
cmp_rc=$?
for f in kite-run record page bad compare; do
  echo "== $f"
  cat "$art/$f.txt"
done
echo "== viewer"
cat "$art/run/viewer.json" 2>/dev/null
tail -5 "$art/run/logs/viewer.log" 2>/dev/null
echo "rc: kite-run $run_rc, record $rec_rc, page $page_rc, bad input $bad_rc, compare $cmp_rc"
[ $run_rc = 0 ] && [ $rec_rc = 0 ] && [ $page_rc = 0 ] && [ $bad_rc = 0 ] && [ $cmp_rc = 0 ]
