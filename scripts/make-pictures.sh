#!/usr/bin/env bash
# Regenerates the README's pictures in docs/images/ from the built-in real face: the viewer's
# window (under xvfb-run) and the paper's Fig. 4 grid (conjugate .. apathy .. beyond level 4).
# BUILD names the build folder (default: build, made by scripts/build.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BUILD:-build}"
[ -x "$build/viewer/apathy-viewer" ] || scripts/build.sh
xvfb-run -a -s '-screen 0 1280x720x24' "$build/viewer/apathy-viewer" --screenshot docs/images/viewer.png --force
"$build/viewer/apathy-render" --grid emotions --size 160x190 --out docs/images/fig4-emotions.png --force
"$build/viewer/apathy-render" --emotion happiness --strength 3 --view three-quarter --size 640x640 --out docs/images/happiness-3.png --force
