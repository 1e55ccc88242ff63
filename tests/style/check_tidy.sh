#!/usr/bin/env bash
# The library (core/) and the programs' shared code (app/) clean of .clang-tidy's checks, read
# with the build's own compile commands.
#   check_tidy.sh SOURCE_DIR BUILD_DIR [DIRS]
# DIRS is a regex of the folders to check (default "core|app"): ctest runs the check as a few
# tests of one process each, so that they share the cores with the rest of the suite.
set -euo pipefail
source_dir=$(cd "$1" && pwd) build_dir=$2 dirs=${3:-core|app}
if [ ! -f "$build_dir/compile_commands.json" ]; then
  echo "no $build_dir/compile_commands.json (configure with CMAKE_EXPORT_COMPILE_COMMANDS=ON)"; exit 1
fi
log="$build_dir/clang-tidy-$(echo "$dirs" | tr -c 'a-z0-9\n' '_').log"
# GCC's warning flags are unknown to clang: not findings. -march=x86-64 overrides the build's
# -march=native, and EIGEN_DONT_VECTORIZE: the lint reads the same code, but Eigen's SIMD paths
# took 2.5x the time with AVX-512 and another 15% with SSE2.
run-clang-tidy -p "$build_dir" -j 1 -quiet -extra-arg=-Wno-unknown-warning-option -extra-arg=-march=x86-64 -extra-arg=-DEIGEN_DONT_VECTORIZE \
  "$source_dir/($dirs)/.*\.cpp\$" >"$log" 2>&1 || status=$?
if [ "${status:-0}" -ne 0 ] || grep -q -E "(warning|error): .*\[[a-z]+-" "$log"; then
  grep -E "(warning|error): .*\[[a-z]+-" "$log" | sed 's/\x1b\[[0-9;]*m//g' | sort -u | head -50
  echo "clang-tidy found the above (full log: $log)"
  exit 1
fi
files=$(grep -c '^clang-tidy' "$log" || true)
if [ "$files" -eq 0 ]; then echo "clang-tidy checked no file under ($dirs)"; exit 1; fi
echo "clang-tidy: $files files of ($dirs) clean"
