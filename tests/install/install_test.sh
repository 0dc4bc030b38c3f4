#!/usr/bin/env bash
# install_test.sh BUILD_DIR SOURCE_DIR: `cmake --install BUILD_DIR --prefix <scratch>` lays
# out what the systemd units expect. For every unit of deploy/systemd, every path of its
# ExecStart/ExecStartPre lines under /opt/kite is looked up in the scratch prefix (with %i
# replaced by each service of each host map, deploy/hosts/*.yaml), and must be an
# executable file; so must the keystore tool; the DDS profile and the config must be there.
# Fails listing every missing path. Starts no process of the project.
set -u
BUILD=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
if ! cmake --install "$BUILD" --prefix "$T/opt" >"$T/install.log" 2>&1; then
  tail -20 "$T/install.log"
  echo "FAIL: cmake --install"
  exit 1
fi
services=$(python3 - "$SRC" <<'PY'
import glob, os, sys, yaml
s = set()
for f in glob.glob(os.path.join(sys.argv[1], "deploy", "hosts", "*.yaml")):
    for h in (yaml.safe_load(open(f)).get("hosts") or {}).values():
        s.update(h.get("services") or [])
print(" ".join(sorted(s)))
PY
)
[ -n "$services" ] || { echo "FAIL: no service in deploy/hosts/*.yaml"; exit 1; }
fail=0
checked=0
need_x() {
  checked=$((checked + 1))
  if [ ! -x "$1" ] || [ -d "$1" ]; then echo "missing or not executable: ${1#"$T/opt"/} ($2)"; fail=1; fi
}
for u in "$SRC"/deploy/systemd/*.service; do
  while IFS= read -r line; do
    path=$(echo "$line" | sed -E 's/^ExecStart(Pre)?=[-@+!:]*//' | awk '{print $1}')
    case "$path" in /opt/kite/*) ;; *) continue ;; esac
    rel=${path#/opt/kite/}
    if [[ "$rel" == *%i* ]]; then
      for s in $services; do need_x "$T/opt/${rel//%i/$s}" "$(basename "$u") %i=$s"; done
    else
      need_x "$T/opt/$rel" "$(basename "$u")"
    fi
  done < <(grep -E '^ExecStart(Pre)?=' "$u")
done
need_x "$T/opt/deploy/security/kite-keystore" "docs/security.md"
for f in deploy/dds/kite_loopback.xml config/default.yaml docs/deployment.md; do
  checked=$((checked + 1))
  [ -f "$T/opt/$f" ] || { echo "missing: $f"; fail=1; }
done
echo "install_test: $checked paths checked for services: $services"
[ $fail -eq 0 ] && echo PASS
exit $fail
