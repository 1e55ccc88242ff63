#!/usr/bin/env bash
# The library (core/) and the programs' shared code (app/) clean of .clang-tidy's checks, read
# with the build's own compile commands.
#   check_tidy.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source_dir=$(cd "$1" && pwd) build_dir=$2
if [ ! -f "$build_dir/compile_commands.json" ]; then
  echo "no $build_dir/compile_commands.json (configure with CMAKE_EXPORT_COMPILE_COMMANDS=ON)"; exit 1
fi
# GCC's warning flags are unknown to clang: not findings.
run-clang-tidy -p "$build_dir" -j "$(nproc)" -quiet -extra-arg=-Wno-unknown-warning-option \
  "$source_dir/(core|app)/.*\.cpp\$" >"$build_dir/clang-tidy.log" 2>&1 || status=$?
if [ "${status:-0}" -ne 0 ] || grep -q -E "(warning|error): .*\[[a-z]+-" "$build_dir/clang-tidy.log"; then
  grep -E "(warning|error): .*\[[a-z]+-" "$build_dir/clang-tidy.log" | sed 's/\x1b\[[0-9;]*m//g' | sort -u | head -50
  echo "clang-tidy found the above (full log: $build_dir/clang-tidy.log)"
  exit 1
fi
echo "clang-tidy: $(grep -c '^clang-tidy' "$build_dir/clang-tidy.log") files of core/ and app/ clean"
