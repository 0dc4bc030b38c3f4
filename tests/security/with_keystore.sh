#!/usr/bin/env bash
# Runs CMD secured: a fresh keystore made by deploy/security/kite-keystore in a scratch
# directory (every identity of the topic table, plus the test identity kite_test that may
# publish every topic), given to CMD as KITE_DDS_KEYSTORE / KITE_DDS_IDENTITY=kite_test
# (the one rule of the DDS test programs, tests/dds/net_args.hpp). Run it inside a network
# namespace (CTest: tests/netns/run_in_netns.sh with-keystore.sh ...).
# usage: with_keystore.sh SRC_DIR BIN_DIR CMD [ARGS...]
set -eu
SRC=${1:?usage: with_keystore.sh SRC_DIR BIN_DIR CMD...}
BIN=${2:?usage: with_keystore.sh SRC_DIR BIN_DIR CMD...}
shift 2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
python3 "$SRC/deploy/security/kite-keystore" init "$T/keystore" --bin "$BIN" \
  --test-identity kite_test >/dev/null || { echo "with_keystore: keystore init failed" >&2; exit 1; }
export KITE_DDS_KEYSTORE="$T/keystore" KITE_DDS_IDENTITY=kite_test
echo "with_keystore: DDS Security on, keystore $KITE_DDS_KEYSTORE, identity kite_test"
"$@"
