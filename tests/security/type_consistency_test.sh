#!/usr/bin/env bash
# Type consistency (docs/security.md "Type consistency", issue 13 item 6): the project's
# reader of steering/command (tests/security/type_probe read) must
#   - match and receive the project's writer (generated kite_msgs::SteeringCommand);
#   - NOT match a writer of the same type name and another layout, sending its
#     TypeInformation and TypeObject, in the partition of its own layout (a service built
#     from another IDL version); Fast DDS 2.9.1's own type check would match it;
#   - NOT match the same writer in the default partition (no type partition at all).
# Run inside a network namespace (CTest does: tests/netns/run_in_netns.sh).
# usage: type_consistency_test.sh BIN_DIR [SECONDS]
set -u
BIN=${1:?usage: type_consistency_test.sh BIN_DIR [SECONDS]}
SECS=${2:-4}
PROBE=$BIN/type_probe
[ -x "$PROBE" ] || { echo "FAIL: $PROBE missing"; exit 1; }
if ip -o link show | grep -qv ' lo:'; then
  echo "FAIL: not inside a network namespace (run via tests/netns/run_in_netns.sh)"; exit 1
fi
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0
domain=71
case_run() {  # LAYOUT EXPECT(match|nomatch)
  local layout=$1 expect=$2
  domain=$((domain + 1))
  "$PROBE" read --domain $domain --seconds "$SECS" > "$TMP/r.$layout" 2> "$TMP/re.$layout" &
  local rp=$!
  sleep 0.5
  "$PROBE" write --domain $domain --seconds "$((SECS - 1))" --layout "$layout" \
    > "$TMP/w.$layout" 2> "$TMP/we.$layout"
  local wrc=$?
  wait $rp
  local rrc=$?
  local r w
  r=$(cat "$TMP/r.$layout")
  w=$(cat "$TMP/w.$layout")
  echo "layout=$layout reader: $r | writer: $w"
  if [ $wrc -ne 0 ] || [ $rrc -ne 0 ]; then
    echo "FAIL: $layout: probe exit writer=$wrc reader=$rrc"; cat "$TMP/we.$layout" "$TMP/re.$layout"
    fail=1; return
  fi
  local mw samples mr
  mw=$(sed -n 's/.*matched_writers=\([0-9]*\).*/\1/p' <<< "$r")
  samples=$(sed -n 's/.*samples=\([0-9]*\).*/\1/p' <<< "$r")
  mr=$(sed -n 's/.*matched_readers=\([0-9]*\).*/\1/p' <<< "$w")
  if [ "$expect" = match ]; then
    if [ "${mw:-0}" -lt 1 ] || [ "${mr:-0}" -lt 1 ] || [ "${samples:-0}" -lt 10 ]; then
      echo "FAIL: $layout: the project's own writer was not matched or delivered nothing"; fail=1
    fi
  else
    if [ "${mw:-1}" -ne 0 ] || [ "${mr:-1}" -ne 0 ] || [ "${samples:-1}" -ne 0 ]; then
      echo "FAIL: $layout: a writer of another layout was matched ($mw writers, $samples samples)"
      fail=1
    fi
  fi
}
case_run project match
case_run other nomatch
case_run other-nopartition nomatch
[ $fail -eq 0 ] && echo "PASS: type consistency"
exit $fail
