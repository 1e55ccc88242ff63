#!/usr/bin/env bash
# docs/BENCHMARKS.md from one run of apathy_bench (and bench_python.py for the Python module's
# overhead): the table of targets (benchmarks/targets.tsv) with today's figures, the machine
# named, the run's output below it as printed. Takes about 6 minutes on 2 cores; run it on a
# quiet machine. Arguments go to apathy_bench (e.g. --benchmark_filter=BM_frame to try one).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
out=build/benchmarks-run
mkdir -p "$out"
{
  echo "$(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo)," \
       "$(. /etc/os-release && echo "$PRETTY_NAME"), Mesa llvmpipe (no GPU)"
  echo "run on $(date -u +%Y-%m-%d) at commit $(git rev-parse --short HEAD)"
} >"$out/machine.txt"
build/benchmarks/apathy_bench --benchmark_out="$out/bench.json" --benchmark_out_format=json "$@" 2>&1 | tee "$out/bench.txt"
python_txt=
if [ -d build/python ] && [ -z "$*" ]; then
  PYTHONPATH=build/python /usr/bin/python3 benchmarks/bench_python.py build/benchmarks/apathy_bench | tee "$out/python.txt"
  python_txt="$out/python.txt"
fi
page=$(mktemp docs/.BENCHMARKS.md.XXXXXX)
{
  python3 benchmarks/benchmark_table.py "$out/bench.json" benchmarks/targets.tsv "$out/machine.txt" $python_txt
  printf '\n## The run, as printed\n\n```\n'
  cat "$out/bench.txt"
  [ -n "$python_txt" ] && { printf '\n$ bench_python.py\n'; cat "$python_txt"; }
  printf '```\n'
} >"$page"
mv "$page" docs/BENCHMARKS.md  # the page is replaced whole, never left half-written
echo "wrote docs/BENCHMARKS.md"
