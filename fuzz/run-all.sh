#!/usr/bin/env bash
# Runs libFuzzer targets (default: all) for SECONDS each (default 600), two at a time, then merges
# what each found into a minimal corpus. Usage: fuzz/run-all.sh [SECONDS] [TARGET...]
# SECONDS=0 only merges an earlier run. The binaries come from $APATHY_FUZZ_BUILD (default
# build-sanitize/, which scripts/test-sanitizers.sh builds). Fork mode keeps a run going after a
# finding, so one pass collects them all: findings go to fuzz-work/findings/, each run's log to
# fuzz-work/<target>.log, and the merged corpus replaces fuzz/corpus/<target>/ (review it with
# git diff before committing; a finding belongs in fuzz/regressions/<target>/ with its fix).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(pts recipe model obj bnd fit_result manifest cache scene)
export APATHY_FUZZ_BUILD=${APATHY_FUZZ_BUILD:-build-sanitize}
mkdir -p fuzz-work/findings
run_one() {
  local target=$1 seconds=$2
  mkdir -p "fuzz-work/$target"
  "$APATHY_FUZZ_BUILD/fuzz/fuzz_$target" -fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1 \
    -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="fuzz-work/findings/$target-" "fuzz-work/$target" "fuzz/corpus/$target" >"fuzz-work/$target.log" 2>&1 || true
  echo "$target: $(grep -E '^#[0-9]+' "fuzz-work/$target.log" | tail -1)"
}
export -f run_one
if [ "$seconds" -gt 0 ]; then
  printf '%s\n' "${targets[@]}" | xargs -P 2 -I{} bash -c "run_one {} $seconds"
fi
for target in "${targets[@]}"; do
  rm -rf "fuzz-work/merged-$target" && mkdir -p "fuzz-work/merged-$target"
  "$APATHY_FUZZ_BUILD/fuzz/fuzz_$target" -merge=1 "fuzz-work/merged-$target" "fuzz/corpus/$target" "fuzz-work/$target" \
    >"fuzz-work/merge-$target.log" 2>&1
  rm -rf "fuzz/corpus/$target" && mv "fuzz-work/merged-$target" "fuzz/corpus/$target"
  echo "$target: corpus of $(ls "fuzz/corpus/$target" | wc -l) inputs"
done
ls fuzz-work/findings
