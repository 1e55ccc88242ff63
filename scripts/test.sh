#!/usr/bin/env bash
# README command 2: install what is missing, build, and pass the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --tests
scripts/build.sh -DAPATHY_BUILD_FUZZ=ON
cd build
ctest --output-on-failure --parallel 2 "$@"
