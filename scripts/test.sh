#!/usr/bin/env bash
# README command 2: install what is missing, build, and pass the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --tests
# The benchmark programs are not tests: scripts/benchmarks.sh builds them (and CI, after this).
scripts/build.sh -DAPATHY_BUILD_FUZZ=ON -DAPATHY_BUILD_BENCHMARKS=OFF
cd build
# Two tests at a time on two cores: an OpenMP thread that has finished its share waits without
# spinning, leaving the core to the other test; glibc keeps freed memory for the next
# allocation instead of unmapping each large block and faulting it in again, and asks for
# transparent huge pages where the kernel gives them on request (Debian's default). What each
# saves is in docs/BENCHMARKS_HISTORY.md ("One unity file per target").
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}
export MALLOC_MMAP_THRESHOLD_=${MALLOC_MMAP_THRESHOLD_:-1073741824} MALLOC_TRIM_THRESHOLD_=${MALLOC_TRIM_THRESHOLD_:-4294967296}
export MALLOC_TOP_PAD_=${MALLOC_TOP_PAD_:-268435456} GLIBC_TUNABLES=${GLIBC_TUNABLES:-glibc.malloc.hugetlb=1}
ctest --output-on-failure --parallel 2 "$@"
