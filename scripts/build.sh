#!/usr/bin/env bash
# Configures and builds apathy (Release) into ./build; arguments are passed to cmake
# (scripts/test.sh adds the fuzz corpora's replay tests).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build --parallel 2
