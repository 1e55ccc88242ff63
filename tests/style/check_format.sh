#!/usr/bin/env bash
# Every C++ file of the project in the layout of .clang-format (clang-format --dry-run): a file
# out of it fails the test and is named, with the command that fixes it.
#   check_format.sh SOURCE_DIR
set -euo pipefail
cd "$1"
mapfile -t files < <(find core app cli viewer python tests benchmarks fuzz examples \
                       \( -name '*.cpp' -o -name '*.hpp' \) -not -path '*/corpus/*' -not -path '*/regressions/*' | sort)
if ! clang-format --dry-run --Werror "${files[@]}" 2>"${TMPDIR:-/tmp}/apathy-format.log"; then
  grep -o '^[^:]*\.[ch]pp' "${TMPDIR:-/tmp}/apathy-format.log" | sort -u | sed 's/^/not formatted: /'
  echo "fix with: clang-format -i FILE (the layout is .clang-format's)"
  exit 1
fi
echo "${#files[@]} files formatted as .clang-format says"
