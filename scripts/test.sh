#!/usr/bin/env bash
# README command 2: install what is missing, build, and pass the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --tests
# The benchmark programs are not tests: scripts/benchmarks.sh builds them (and CI, after this).
scripts/build.sh -DAPATHY_BUILD_FUZZ=ON -DAPATHY_BUILD_BENCHMARKS=OFF
cd build
# Two tests at a time on two cores: an OpenMP thread that has finished its share waits without
# spinning, leaving the core to the other test (the suite took 119 s instead of 139 s).
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}
ctest --output-on-failure --parallel 2 "$@"
