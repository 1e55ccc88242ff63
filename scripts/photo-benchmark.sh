#!/usr/bin/env bash
# The photo benchmark with ground truth (docs/PHOTO_BENCHMARK.md): builds it and prints its tables.
#   scripts/photo-benchmark.sh [--persons N] [--views V] [--learn-landmarks yes]
#                              [--person-weights 300,1000,3000] [--expression-weights 1,3,30,300] [--save DIR]
#                              [--real-photos yes] [--close-up-mm 400 [--pinhole-gains 0.02,0.05,0.1]]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh >/dev/null
build/benchmarks/apathy_photo_truth "$@"
