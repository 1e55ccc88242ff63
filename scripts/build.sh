#!/usr/bin/env bash
# Configures and builds the whole of apathy (Release) into ./build; arguments are passed to cmake
# after the defaults (scripts/test.sh adds the fuzz corpora's replay tests). The parts are switched
# on by name, since scripts/demo.sh configures the same folder for the viewer alone.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DAPATHY_BUILD_TESTS=ON -DAPATHY_BUILD_BENCHMARKS=ON \
      -DAPATHY_BUILD_CLI=ON -DAPATHY_BUILD_VIEWER=ON -DAPATHY_BUILD_PYTHON=ON "$@" >/dev/null
cmake --build build --parallel 2
