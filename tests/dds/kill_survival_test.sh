#!/bin/bash
# kill_survival_test.sh BIN_DIR [KILLS] [writer/reader flags...]  (run inside run_in_netns.sh)
#
# A participant that is SIGKILLed must not take the others down. A reader and a steady
# writer share a topic with a victim writer (1 kHz each, the project's default DDS
# settings) that is started and SIGKILLed KILLS times (default 60) at varying points of its
# life. Passes if the reader and the steady writer run to their normal end (exit 0), the
# reader still receives, and no process reports an interprocess-lock exception.
#
# With the Fast DDS 2.9 SHM transport next to data-sharing (the project default until
# 2026-12-16) the reader and the steady writer aborted after 24, 38 and 66 kills ("Interprocess
# mutex timeout when locking. Possible deadlock: owner died without unlocking?"): a killed
# process can leave a shared port mutex locked. docs/dds.md, "SIGKILL and shared memory".
set -u
BIN=$1
KILLS=${2:-60}
shift $(($# >= 2 ? 2 : 1))
OUT=$(mktemp -d)
trap 'kill -9 $V 2>/dev/null; kill $S $R 2>/dev/null; rm -rf "$OUT"' EXIT
V=
# The steady writer outlives the kill loop (KILLS x 0.3 s on average) by a few seconds.
STEADY=$((KILLS * 300 + 6000))
"$BIN/dds_test_reader" --domain 37 --timeout-ms $((STEADY + 30000)) --linger-ms 1500 "$@" \
  > "$OUT/r.out" 2> "$OUT/r.err" &
R=$!
sleep 0.3
"$BIN/dds_test_writer" --domain 37 --count "$STEADY" --period-ms 1 "$@" > "$OUT/s.out" 2> "$OUT/s.err" &
S=$!
sleep 1
for i in $(seq 1 "$KILLS"); do
  "$BIN/dds_test_writer" --domain 37 --count 1000000 --period-ms 1 "$@" > /dev/null 2>> "$OUT/v.err" &
  V=$!
  # 0.15-0.45 s: the victim dies while matching, while writing, or in between.
  sleep "0.$(( (i * 7) % 4 * 10 + 15 ))"
  kill -9 "$V" 2>/dev/null
  wait "$V" 2>/dev/null
  if ! kill -0 "$S" 2>/dev/null || ! kill -0 "$R" 2>/dev/null; then
    echo "FAIL: a survivor died after kill $i"
    break
  fi
done
V=
echo "kills: $i"
wait "$S"
src=$?
wait "$R"
rrc=$?
echo "steady writer: exit $src, $(tr '\n' ' ' < "$OUT/s.out")"
echo "reader: exit $rrc, $(tr '\n' ' ' < "$OUT/r.out")"
fail=0
[ $src -eq 0 ] || { echo "FAIL: steady writer exit $src"; fail=1; }
[ $rrc -eq 0 ] || { echo "FAIL: reader exit $rrc"; fail=1; }
received=$(sed -n 's/^received=//p' "$OUT/r.out")
[ "${received:-0}" -ge $((STEADY / 2)) ] || { echo "FAIL: received ${received:-none}"; fail=1; }
if grep -l -i "interprocess\|terminate called" "$OUT/r.err" "$OUT/s.err" > /dev/null; then
  echo "FAIL: a survivor reported:"
  grep -h -i "interprocess\|terminate called" "$OUT/r.err" "$OUT/s.err" | sort | uniq -c
  fail=1
fi
exit $fail
