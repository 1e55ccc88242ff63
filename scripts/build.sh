#!/usr/bin/env bash
# Configures and builds the whole of apathy (Release) into ./build; arguments are passed to cmake
# after the defaults (scripts/test.sh adds the fuzz corpora's replay tests). The parts are switched
# on by name, since scripts/demo.sh configures the same folder for the viewer alone.
#
# Each target compiles as one unity file (CMAKE_UNITY_BUILD, batch size 0): Eigen's templates are
# parsed and instantiated once per target instead of once per source, which halves a fresh
# build (docs/BENCHMARKS_HISTORY.md). An edit then recompiles its whole target; for
# day-to-day work configure with -DCMAKE_UNITY_BUILD=OFF (scripts/test-sanitizers.sh compiles
# file by file, so CI builds both ways: each source on its own, and all of a target's together).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=0 \
      -DAPATHY_BUILD_TESTS=ON -DAPATHY_BUILD_BENCHMARKS=ON -DAPATHY_BUILD_CLI=ON -DAPATHY_BUILD_VIEWER=ON \
      -DAPATHY_BUILD_PYTHON=ON "$@" >/dev/null
cmake --build build --parallel 2
