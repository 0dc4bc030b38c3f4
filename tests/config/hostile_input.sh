#!/usr/bin/env bash
# hostile_input.sh KIND OPTION -- COMMAND [ARGS...]
# Makes one hostile config input in a fresh temporary folder and checks, through
# expect_exit.sh (so inside a network namespace), that `COMMAND ARGS OPTION FILE` exits 2
# within 5 s (the bound is a hang detector: a FIFO blocks forever and /dev/zero never ends
# without the checks) with a message naming the file and the reason. KIND:
#   deep   100000 nested '[' (yaml-cpp would recurse / queue a token per bracket)
#   fifo   a named pipe with no writer
#   big    a regular file one byte over the 1 MiB limit
#   dir    a directory
#   zero   /dev/zero
set -uo pipefail
kind=$1
option=$2
shift 2
[ "${1:-}" = "--" ] || { echo "usage: hostile_input.sh KIND OPTION -- COMMAND..." >&2; exit 99; }
shift
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
case "$kind" in
  deep)
    file=$tmp/deep.yaml
    python3 -c "import sys; n = 100000; sys.stdout.write('mpc: ' + '[' * n + ']' * n + '\n')" >"$file"
    reason="line 1, column 38: nested deeper than 32 levels" ;;
  fifo)
    file=$tmp/fifo.yaml
    mkfifo "$file"
    reason="is a FIFO, expected a regular YAML file" ;;
  big)
    file=$tmp/big.yaml
    { echo "mpc: {horizon: 30}"; head -c $((1024 * 1024 - 18)) /dev/zero | tr '\0' '#'; } >"$file"
    reason="larger than 1048576 bytes \\(1 MiB\\)" ;;
  dir)
    file=$tmp/folder.yaml
    mkdir "$file"
    reason="is a directory, expected a regular YAML file" ;;
  zero)
    file=/dev/zero
    reason="is a character device, expected a regular YAML file" ;;
  *) echo "unknown kind $kind" >&2; exit 99 ;;
esac
start=$(date +%s%N)
timeout 5 bash "$here/expect_exit.sh" 2 "$file" "$reason" -- "$@" "$option" "$file"
rc=$?
echo "elapsed $(( ($(date +%s%N) - start) / 1000000 )) ms"
[ $rc -eq 124 ] && echo "FAIL: no exit within 5 s"
exit $rc
