#!/usr/bin/env bash
# README command 1: install what is missing, build, and open the viewer on the built-in cohort.
# Only the viewer is built (no tests, benchmarks, command line or Python module: scripts/test.sh
# builds those). Without a display (no DISPLAY), it runs under xvfb-run and saves a screenshot.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --viewer
# One unity file per target, as scripts/build.sh configures the same folder (see there).
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=0 \
      -DAPATHY_BUILD_TESTS=OFF -DAPATHY_BUILD_BENCHMARKS=OFF -DAPATHY_BUILD_CLI=OFF -DAPATHY_BUILD_PYTHON=OFF \
      -DAPATHY_BUILD_FUZZ=OFF >/dev/null
cmake --build build --parallel 2 --target apathy-viewer
if [ -n "${DISPLAY:-}" ]; then
  exec build/viewer/apathy-viewer "$@"
fi
echo "no display: rendering the viewer under xvfb-run to apathy-viewer.png"
exec xvfb-run -a -s '-screen 0 1280x720x24' build/viewer/apathy-viewer --screenshot apathy-viewer.png "$@"
