#!/usr/bin/env bash
# Installs every Debian package the project needs. Idempotent; run as root on a fresh
# Debian 12 machine. Node packages for the ecosystem checks go into tests/node/
# (project-local, from package-lock.json). libboost-dev: Boost.Beast/Asio of kite-viewer;
# chromium: the headless browser of the viewer page test (tests/viewer).
set -euo pipefail
PKGS=(
  build-essential cmake ninja-build pkg-config git
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools default-jre-headless
  libeigen3-dev libspdlog-dev libfmt-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libcli11-dev nlohmann-json3-dev zlib1g-dev liblz4-dev libzstd-dev
  python3 python3-matplotlib python3-numpy
  clang-format clang-tidy iproute2 util-linux procps
  clang libclang-rt-dev  # libFuzzer and the sanitizer runtimes of the fuzz targets (tests/fuzz)
  python3-yaml  # tests/install reads the host maps
  libboost-dev chromium
  openssl libssl-dev tcpdump  # DDS Security: kite-keystore, the keystore checks, the capture test
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all Debian packages present"
fi
here=$(cd "$(dirname "$0")/.." && pwd)
# Node and npm (Debian's, unless the machine already has them) for the ecosystem checks in
# tests/node: they are part of the suite, so a missing Node is an install step, not a skip.
if ! command -v npm >/dev/null 2>&1; then
  echo "setup: installing nodejs npm"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends nodejs npm
fi
# Also when package.json gained a dependency since the last install (npm ls fails).
if [ -f "$here/tests/node/package.json" ] && { [ ! -d "$here/tests/node/node_modules" ] || ! (cd "$here/tests/node" && npm ls --silent >/dev/null 2>&1); }; then
  (cd "$here/tests/node" && npm install --no-audit --no-fund --silent)
fi
