#!/bin/sh
# run_in_netns.sh CMD [ARGS...]
#
# Runs CMD in a fresh, empty network namespace (unshare -n) whose only interface is a
# loopback brought up here, so that nothing a test starts can reach or be reached from
# any other address, and tests never see each other's DDS discovery traffic.
# Exit code: CMD's; 125 if the namespace cannot be created.
#
# As root: unshare -n. Otherwise: unshare -r -n (user namespace mapped to root), which
# needs unprivileged user namespaces.
#
# Fast DDS environment is made deterministic: no stray profile files, no discovery
# server environment (the project builds its profile in code).
set -eu

if [ "$#" -eq 0 ]; then
  echo "usage: $0 CMD [ARGS...]" >&2
  exit 125
fi

if [ "${KITE_NETNS_INNER:-}" = "1" ]; then
  unset KITE_NETNS_INNER
  IP=$(command -v ip || echo /usr/sbin/ip)
  "$IP" link set lo up || { echo "run_in_netns: cannot bring lo up" >&2; exit 125; }
  if "$IP" -o addr show scope global | grep -q .; then
    echo "run_in_netns: namespace unexpectedly has global addresses" >&2
    exit 125
  fi
  exec "$@"
fi

if [ "$(id -u)" -eq 0 ]; then
  UNSHARE="unshare -n"
else
  UNSHARE="unshare -r -n"
fi
SELF=$(readlink -f "$0")
# Unset rather than set empty (DDS-NOTES).
unset FASTRTPS_DEFAULT_PROFILES_FILE ROS_DISCOVERY_SERVER 2>/dev/null || true
export SKIP_DEFAULT_XML_FILE=1
export KITE_NETNS_INNER=1
# exec: CMD's exit status becomes ours (unshare fails with its own non-zero status).
exec $UNSHARE /bin/sh "$SELF" "$@"
