#!/usr/bin/env bash
# The library (core/) and the programs' shared code (app/) clean of .clang-tidy's checks, read
# with the build's own compile commands.
#   check_tidy.sh SOURCE_DIR BUILD_DIR [DIRS]
# DIRS is a regex of the folders to check (default "core|app"): ctest runs the check as a few
# tests of one process each, so that they share the cores with the rest of the suite.
#
# A unity build (scripts/build.sh configures one) compiles generated files that each include a
# target's sources; its compile commands name only those. Then the unity files that include a
# source under DIRS are linted, and what the checks find in the included sources is reported as
# it is in headers: Eigen's templates are read once per unity file instead of once per source.
set -euo pipefail
source_dir=$(cd "$1" && pwd) build_dir=$2 dirs=${3:-core|app}
commands="$build_dir/compile_commands.json"
if [ ! -f "$commands" ]; then
  echo "no $commands (configure with CMAKE_EXPORT_COMPILE_COMMANDS=ON)"; exit 1
fi
log="$build_dir/clang-tidy-$(echo "$dirs" | tr -c 'a-z0-9\n' '_').log"
# GCC's warning flags are unknown to clang: not findings. -march=x86-64 overrides the build's
# -march=native, and EIGEN_DONT_VECTORIZE: the lint reads the same code, but Eigen's SIMD paths
# took 2.5x the time with AVX-512 and another 15% with SSE2.
extra=(-extra-arg=-Wno-unknown-warning-option -extra-arg=-march=x86-64 -extra-arg=-DEIGEN_DONT_VECTORIZE)
mapfile -t unity_files < <(grep -o '"file": *"[^"]*/Unity/unity_[0-9]*_cxx\.cxx"' "$commands" | sed 's/.*"\([^"]*\)"$/\1/' | sort -u)
sources=()
if [ ${#unity_files[@]} -gt 0 ]; then
  for unity in "${unity_files[@]}"; do
    grep -q -E "^#include \"$source_dir/($dirs)/" "$unity" && sources+=("$unity")
  done
  status=0
  for unity in "${sources[@]}"; do
    # The generated file's own includes of .cpp files are what a unity build is, not a finding.
    grep -o -E "^#include \"$source_dir/[^\"]*\.cpp\"" "$unity" | sed 's/^#include "/clang-tidy /; s/"$//'
    clang-tidy --config-file="$source_dir/.clang-tidy" -checks=-bugprone-suspicious-include \
      -header-filter="^$source_dir/(core|app)/.*\.(hpp|cpp)\$" -p "$build_dir" -quiet "${extra[@]}" "$unity" || status=$?
  done >"$log" 2>&1
else
  run-clang-tidy -p "$build_dir" -j 1 -quiet "${extra[@]}" "$source_dir/($dirs)/.*\.cpp\$" >"$log" 2>&1 || status=$?
fi
if [ "${status:-0}" -ne 0 ] || grep -q -E "(warning|error): .*\[[a-z]+-" "$log"; then
  grep -E "(warning|error): .*\[[a-z]+-" "$log" | sed 's/\x1b\[[0-9;]*m//g' | sort -u | head -50
  echo "clang-tidy found the above (full log: $log)"
  exit 1
fi
files=$(grep -c -E "^clang-tidy.* $source_dir/($dirs)/" "$log" || true)
if [ "$files" -eq 0 ]; then echo "clang-tidy checked no file under ($dirs)"; exit 1; fi
echo "clang-tidy: $files files of ($dirs) clean"
