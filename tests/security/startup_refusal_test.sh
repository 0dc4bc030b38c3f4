#!/bin/bash
# Start-up refusals of a bad keystore (docs/security.md): tampered permissions, an expired
# certificate, a not-yet-valid certificate, a certificate of another CA and a missing key
# file are each refused by `kite-keystore check` and by a service at start, with exit 2
# and the file named, before any DDS entity exists. A good keystore passes both.
# Run inside a network namespace (the service would create a participant if it accepted):
#   tests/netns/run_in_netns.sh tests/security/startup_refusal_test.sh BUILD/bin SOURCE_DIR
set -u
BIN=$1
SRC=$2
KS_TOOL="$SRC/deploy/security/kite-keystore"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0

python3 "$KS_TOOL" init "$T/good" --bin "$BIN" >/dev/null || { echo "FAIL: init"; exit 1; }
python3 "$KS_TOOL" init "$T/other" --bin "$BIN" >/dev/null || { echo "FAIL: init other"; exit 1; }

# service KEYSTORE EXTRA... -> stdout+stderr in $T/out, exit code returned
service() {
  local ks=$1
  shift
  timeout 20 "$BIN/kite-tracking_loop" --config "$SRC/config/default.yaml" --domain-id 9 \
    --set dds.security.enabled=true --set "dds.security.keystore=$ks" "$@" >"$T/out" 2>&1
}

# expect_refused CASE KEYSTORE FILE REASON: check and service both name FILE and REASON.
expect_refused() {
  local name=$1 ks=$2 file=$3 reason=$4
  python3 "$KS_TOOL" check "$ks" >"$T/check" 2>&1
  local rc=$?
  if [ $rc -ne 1 ] || ! grep -q -- "$file: .*$reason" "$T/check"; then
    echo "FAIL $name: kite-keystore check exit $rc, expected 1 naming $file ($reason):"
    cat "$T/check"
    fail=1
  fi
  service "$ks"
  rc=$?
  if [ $rc -ne 2 ] || ! grep -q -- "$file: .*$reason" "$T/out"; then
    echo "FAIL $name: kite-tracking_loop exit $rc, expected 2 naming $file ($reason):"
    tail -5 "$T/out"
    fail=1
  else
    echo "ok   $name: exit 2, $(grep -o -- "$file: .*" "$T/out" | head -1)"
  fi
}

# A good keystore: check passes, the service's configuration is accepted.
if ! python3 "$KS_TOOL" check "$T/good" >"$T/check"; then
  echo "FAIL good keystore refused by check:"
  cat "$T/check"
  fail=1
fi
service "$T/good" --check-config
if [ $? -ne 0 ]; then
  echo "FAIL good keystore: kite-tracking_loop --check-config:"
  tail -5 "$T/out"
  fail=1
fi

# Tampered permissions: the signed text changed after signing (tracking_loop now also
# claims guidance/heading_command).
cp -r "$T/good" "$T/tampered"
P="$T/tampered/identities/tracking_loop/permissions.p7s"
sed -i 's|<topic>steering/command</topic>|<topic>guidance/heading_command</topic>|' "$P"
expect_refused tampered "$T/tampered" "$P" "does not verify"

# Expired certificate.
cp -r "$T/good" "$T/expired"
python3 "$KS_TOOL" add "$T/expired" tracking_loop --start 2020-01-01 --end 2020-06-01 >/dev/null
expect_refused expired "$T/expired" "$T/expired/identities/tracking_loop/cert.pem" "expired"

# Not yet valid.
cp -r "$T/good" "$T/future"
python3 "$KS_TOOL" add "$T/future" tracking_loop --start 2099-01-01 --end 2099-06-01 >/dev/null
expect_refused future "$T/future" "$T/future/identities/tracking_loop/cert.pem" "not yet valid"

# Certificate (and its key) of another CA.
cp -r "$T/good" "$T/foreign"
cp "$T/other/identities/tracking_loop/cert.pem" "$T/other/identities/tracking_loop/key.pem" \
  "$T/foreign/identities/tracking_loop/"
expect_refused other-ca "$T/foreign" "$T/foreign/identities/tracking_loop/cert.pem" \
  "not issued by the identity CA\|not signed by"

# Missing key file.
cp -r "$T/good" "$T/nokey"
rm "$T/nokey/identities/tracking_loop/key.pem"
expect_refused missing-key "$T/nokey" "$T/nokey/identities/tracking_loop/key.pem" \
  "cannot read\|missing"

# Mismatched key (another identity's key beside this certificate).
cp -r "$T/good" "$T/mismatch"
cp "$T/good/identities/estimator/key.pem" "$T/mismatch/identities/tracking_loop/key.pem"
expect_refused mismatched-key "$T/mismatch" "$T/mismatch/identities/tracking_loop/key.pem" \
  "does not \(match\|belong\)"

[ $fail -eq 0 ] && echo "startup_refusal_test: all refused as expected"
exit $fail
