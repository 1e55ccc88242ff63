#!/usr/bin/env bash
# README command 1: install what is missing, build, and open the viewer on the built-in cohort.
# Without a display (no DISPLAY), it runs under xvfb-run and saves a screenshot instead.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
if [ -n "${DISPLAY:-}" ]; then
  exec build/viewer/apathy-viewer "$@"
fi
echo "no display: rendering the viewer under xvfb-run to apathy-viewer.png"
exec xvfb-run -a -s '-screen 0 1280x720x24' build/viewer/apathy-viewer --screenshot apathy-viewer.png "$@"
