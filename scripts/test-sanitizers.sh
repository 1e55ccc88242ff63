#!/usr/bin/env bash
# The test suite built with clang under AddressSanitizer + UndefinedBehaviorSanitizer (undefined
# behaviour aborts, leaks fail, Eigen's index assertions are on), plus a 10-second libFuzzer run
# of every reader. CI runs it after scripts/test.sh.
#   scripts/test-sanitizers.sh [--all] [ctest arguments]
# By default it builds and runs what parses, indexes and allocates: the library's own tests (ctest
# label core), the viewer's state (viewer) and the readers' fuzzers (fuzz), and builds the soak's
# program (scripts/soak.sh). --all also builds the programs and runs their tests (cli, render,
# gui): thin layers over the same code, and a second full build, which CI's time does not allow.
set -euo pipefail
cd "$(dirname "$0")/.."
all=false
if [ "${1:-}" = "--all" ]; then all=true; shift; fi
scripts/install-deps.sh --sanitizers
# -O2: Eigen code at -O1 ran the suite 30x slower than Release; benchmarks are not built. Nor is
# the Python module: an instrumented extension cannot load into the uninstrumented interpreter
# (the core it binds is what this build checks).
cmake -S . -B build-sanitize -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Sanitize \
      -DCMAKE_CXX_FLAGS_SANITIZE="-O2 -gline-tables-only" -DAPATHY_FUZZ=ON -DAPATHY_BUILD_BENCHMARKS=OFF \
      -DAPATHY_BUILD_PYTHON=OFF >/dev/null
if $all; then
  cmake --build build-sanitize --parallel 2
  labels="."
else
  cmake --build build-sanitize --parallel 2 --target test_core test_viewer soak_viewer_state apathy_fuzzers
  labels="^(core|viewer|fuzz)$"
fi
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# Leaks inside Mesa, X and fontconfig (not apathy's) are listed in tests/sanitizers/lsan.supp.
export LSAN_OPTIONS="suppressions=$(pwd)/tests/sanitizers/lsan.supp:print_suppressions=0"
cd build-sanitize
# Numeric repeats that the Release suite (scripts/test.sh) runs in seconds take minutes here (20 to
# 60 times as long): rank cross-validation on the 24,591-vertex head, the CLI's default evaluation
# with its rank search, the engines' equivalence on planted and real-face cohorts (265 s for the
# planted one), the built-in cohort's draws beyond one ("counts, IDs"), its classification and
# apathy, the kit comparison of the face asset, the 43 annotated real photos detected and fitted
# one by one (134 s: dlib's detector templates are compiled into the photo layer) and the 68
# labelled ones, the built-in
# face's 180 read-back fits and 108 landmark fits. Their code paths run here on planted data ("the
# rank rule on a planted tensor", "train_cross_validated", the fold tests, "lambdas from the
# evaluation's own folds", the CLI's fits of a planted shape, the procedural cohort's landmark
# fits), on the built-in face's readings of its own faces ("reading: the residual grows"), on one
# drawing of the built-in cohort and on real photos ("photo edit on real photos").
slow_numeric_repeats="recorded ranks are the ones the rank rule chooses|reading: every method reads back|reading: with 0.5 mm Gaussian noise|evaluate writes report.json with every figure|folds of a factored real-face cohort from its coefficients give the evaluation|folds in the span of the data|cohort: nearest-centroid emotion classification|real photos: faces ranked by confidence match the annotated|reading a landmark fit|builtin cohort: 100 x 25|the rank rule keeps every planted person|cohort: the synthesised apathy shape|cohort: neutral is not apathy|cohort: the same seed|cohort: the mouth is closed|cohort: no degenerate|built-in face asset: equal to the kit|labelled real photos"
ctest --output-on-failure --parallel 2 -L "$labels" -E "$slow_numeric_repeats" "$@"
