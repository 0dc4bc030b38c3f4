#!/bin/sh
# systemd_verify.sh SOURCE_DIR: the unit templates of deploy/systemd/ pass
# `systemd-analyze verify` (instantiated as kite@estimator.service etc., with /opt/kite
# pointed at a scratch tree of stub executables, since nothing is installed here);
# without systemd-analyze, a syntax check of the sections and keys that matter.
set -u
SRC=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
die() { echo "FAIL: $*"; fail=1; }
U="$SRC/deploy/systemd"
for k in "Restart=on-failure" "CPUSchedulingPolicy=fifo" "LimitMEMLOCK=" "Environment=SKIP_DEFAULT_XML_FILE=1" \
         "UnsetEnvironment=FASTRTPS_DEFAULT_PROFILES_FILE ROS_DISCOVERY_SERVER" "ExecStart=/opt/kite/bin/kite-%i"; do
  grep -q "^$k" "$U/kite@.service" || die "kite@.service lacks $k"
done
grep -q "network-online" "$U"/*.service "$U"/*.target | grep -v '^#' && true
if grep -v '^#' "$U"/*.service "$U"/*.target | grep -q "network-online"; then
  die "a unit depends on network-online.target"
fi
mkdir -p "$T/units" "$T/opt/bin" "$T/opt/deploy/systemd" "$T/opt/deploy/discovery"
for s in kite_sim sensor_acquisition estimator path_planner mpc_guidance tracking_loop recorder; do
  printf '#!/bin/sh\nexit 0\n' > "$T/opt/bin/kite-$s"
done
printf '#!/bin/sh\nexit 0\n' > "$T/opt/deploy/systemd/kite-wait-addresses"
printf '#!/bin/sh\nexit 0\n' > "$T/opt/deploy/discovery/kite-discovery-server"
chmod +x "$T"/opt/bin/* "$T"/opt/deploy/*/*
for f in "$U"/*.service "$U"/*.target; do
  sed "s|/opt/kite|$T/opt|g" "$f" > "$T/units/$(basename "$f")"
done
cp "$T/units/kite@.service" "$T/units/kite@estimator.service"
cp "$T/units/kite@.service" "$T/units/kite@mpc_guidance.service"
if command -v systemd-analyze >/dev/null 2>&1; then
  cd "$T/units"
  out=$(SYSTEMD_LOG_LEVEL=notice systemd-analyze verify --man=no kite@estimator.service \
        kite@mpc_guidance.service kite-discovery-server.service kite.target 2>&1)
  rc=$?
  # Only complaints about our own files count (the host's other units are not ours).
  ours=$(echo "$out" | grep -E "kite[@.-]" | grep -v "^$")
  echo "systemd-analyze verify: exit $rc"
  [ -n "$out" ] && echo "$out" | head -20
  [ -z "$ours" ] || die "systemd-analyze complains about our units"
  [ $rc -eq 0 ] || [ -z "$ours" ] || die "systemd-analyze exit $rc"
else
  echo "systemd-analyze not found: syntax check only"
  for f in "$U"/*.service "$U"/*.target; do
    awk '/^[[:space:]]*(#|$)/ {next} /^\[(Unit|Service|Install)\]$/ {next}
         /^[A-Za-z]+=/ {next} {print FILENAME ": bad line: " $0; bad=1} END {exit bad}' "$f" || fail=1
  done
fi
[ $fail -eq 0 ] && echo PASS
exit $fail
