#!/usr/bin/env bash
# deploy/quickstart.sh: the README's first command. Installs the Debian packages (sudo when
# not root), builds build/ (Release, Ninja, -j2) and runs the main job: a 60 s closed-loop
# flight of the paper's reel-out scenario against the simulator, written to runs/quickstart,
# via deploy/kite-run when it exists; until then kite-version (version + validated config).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
if [ "$(id -u)" -eq 0 ]; then
  bash deploy/setup.sh
else
  sudo bash deploy/setup.sh
fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
if [ -f deploy/kite-run ]; then
  if [ -x deploy/kite-run ]; then runner=(deploy/kite-run); else runner=(bash deploy/kite-run); fi
  exec "${runner[@]}" --scenario config/scenarios/paper_reelout.yaml --duration 60 \
    --out runs/quickstart
fi
exec build/bin/kite-version
