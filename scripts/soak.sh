#!/usr/bin/env bash
# Random panel actions on the viewer's GL-free state for SECONDS (default 600: ten minutes),
# built under AddressSanitizer + UndefinedBehaviorSanitizer with LeakSanitizer on: no crash, no
# leak, and resident memory flat (tests/soak/soak_state.cpp). CI runs a short one after the
# sanitizer suite. usage: scripts/soak.sh [SECONDS] [BUILD_DIR, default build-sanitize]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}" build="${2:-build-sanitize}"
if [ ! -x "$build/tests/soak_viewer_state" ]; then
  echo "apathy: $build/tests/soak_viewer_state is not built (scripts/test-sanitizers.sh builds build-sanitize)" >&2
  exit 1
fi
# A small quarantine, so that memory that ASan holds back from reuse does not look like growth.
export ASAN_OPTIONS="detect_leaks=1:quarantine_size_mb=32"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
"$build/tests/soak_viewer_state" "$seconds"
