#!/usr/bin/env bash
# The whole test suite again, built with clang under AddressSanitizer + UndefinedBehaviorSanitizer
# (undefined behaviour aborts, leaks fail), plus a 10-second libFuzzer run of every reader
# (ctest label fuzz). CI runs it after scripts/test.sh. Takes about a quarter of an hour on two cores.
# Extra arguments go to ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --sanitizers
# -O2: Eigen code at -O1 ran the suite 30x slower than Release; benchmarks are not built. Nor is
# the Python module: an instrumented extension cannot load into the uninstrumented interpreter
# (the core it binds is what this build checks).
cmake -S . -B build-sanitize -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Sanitize \
      -DCMAKE_CXX_FLAGS_SANITIZE="-O2 -gline-tables-only" -DAPATHY_FUZZ=ON -DAPATHY_BUILD_BENCHMARKS=OFF \
      -DAPATHY_BUILD_PYTHON=OFF >/dev/null
cmake --build build-sanitize --parallel 2
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# Leaks inside Mesa, X and fontconfig (not apathy's) are listed in tests/sanitizers/lsan.supp.
export LSAN_OPTIONS="suppressions=$(pwd)/tests/sanitizers/lsan.supp:print_suppressions=0"
cd build-sanitize
# Numeric repeats that the Release suite (scripts/test.sh) runs in seconds take minutes here: rank
# cross-validation on the 24,591-vertex head, the CLI's default evaluation with its rank search,
# both engines of a real-face evaluation (3-6.5 min each), the built-in cohort's classification
# (50 s), the 43 annotated real photos detected and fitted one by one (134 s: dlib's detector
# templates are compiled into the photo layer, so they run instrumented), and the built-in face's
# 180 read-back fits (45 s) and 108 landmark fits. Their code paths run here on planted data ("the
# rank rule on a planted tensor", "train_cross_validated", "folds in the span", the streamed
# folds, the CLI's fits of a planted shape, which read it through the training persons, the
# procedural cohort's landmark fits), on the built-in face's readings of its own faces ("reading:
# the residual grows") and on one real photo ("real photo from the command line").
slow_numeric_repeats="recorded ranks are the ones the rank rule chooses|reading: every method reads back|reading: with 0.5 mm Gaussian noise|evaluate writes report.json with every figure|folds of a factored real-face cohort from its coefficients give the evaluation|cohort: nearest-centroid emotion classification|real photos: faces ranked by confidence match the annotated|reading a landmark fit"
ctest --output-on-failure --parallel 2 -E "$slow_numeric_repeats" "$@"
