#!/usr/bin/env bash
# expect_exit.sh RC REGEX [REGEX...] -- COMMAND [ARGS...]
# Runs COMMAND (inside tests/netns/run_in_netns.sh when that wrapper exists, so that no
# process of a test can reach the network), then checks that it exits with RC and that its
# combined stdout+stderr matches every extended REGEX. Prints the output on failure.
set -uo pipefail
want_rc=$1
shift
regexes=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  regexes+=("$1")
  shift
done
[ "${1:-}" = "--" ] || { echo "usage: expect_exit.sh RC REGEX... -- COMMAND..." >&2; exit 99; }
shift
here=$(cd "$(dirname "$0")" && pwd)
wrapper="$here/../netns/run_in_netns.sh"
if [ -f "$wrapper" ]; then
  out=$(sh "$wrapper" "$@" 2>&1)
else
  out=$("$@" 2>&1)
fi
rc=$?
fail=0
if [ "$rc" != "$want_rc" ]; then
  echo "FAIL: exit code $rc, expected $want_rc"
  fail=1
fi
for re in "${regexes[@]}"; do
  if ! grep -Eq -- "$re" <<<"$out"; then
    echo "FAIL: output does not match: $re"
    fail=1
  fi
done
if [ $fail -ne 0 ]; then
  echo "--- command: $*"
  echo "--- output:"
  echo "$out"
  exit 1
fi
echo "PASS: exit $rc, output matches ${#regexes[@]} pattern(s)"
