#!/usr/bin/env python3
"""docs/BENCHMARKS.md from one run: every target of benchmarks/targets.tsv beside its figure.

    benchmark_table.py BENCH_JSON TARGETS_TSV MACHINE_TXT [PYTHON_TXT] > BENCHMARKS.md

BENCH_JSON is apathy_bench's --benchmark_out (JSON), MACHINE_TXT what scripts/benchmarks.sh
wrote about the machine, PYTHON_TXT bench_python.py's output (its overhead lines). Figures are
the run's own numbers, rounded to three significant digits; the run's console output is quoted
below the table by the script, as printed."""
import json
import sys

TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def runs_by_name(report):
    """Benchmark name (without its /iterations: and /min_time: tails) -> the run to read: the
    mean of its repetitions when it has them, else its one run."""
    runs = {}
    for b in report["benchmarks"]:
        parts = [p for p in b["run_name"].split("/") if not p.split(":")[0] in ("iterations", "min_time", "repeats", "manual_time", "real_time")]
        name = "/".join(parts)
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "mean":
                runs[name] = b
        elif name not in runs or runs[name].get("run_type") != "aggregate":
            runs[name] = b
    return runs


def three_digits(x):
    return f"{x:.3g}" if abs(x) < 1000 else f"{x:,.0f}"


def figure(measure, runs, python):
    """(value, text) of a measure, or (None, why not)."""
    kind, _, what = measure.partition(":")
    if kind == "time":
        run = runs.get(what)
        if not run:
            return None, "not in this run"
        ms = run["real_time"] * TO_MS[run["time_unit"]]
        return ms, (f"{three_digits(ms / 1000)} s" if ms >= 1000 else f"{three_digits(ms)} ms")
    if kind == "counter":
        name, _, counter = what.rpartition(":")
        run = runs.get(name)
        if not run or counter not in run:
            return None, "not in this run"
        unit = " MiB" if counter.endswith("MiB") else "x" if counter in ("x_training", "peak_over_tensor") else ""
        return run[counter], f"{three_digits(run[counter])}{unit}"
    if kind == "ratio":
        a, b = what.split("/", 1)
        if a not in runs or b not in runs:
            return None, "not in this run"
        ratio = (runs[a]["real_time"] * TO_MS[runs[a]["time_unit"]]) / (runs[b]["real_time"] * TO_MS[runs[b]["time_unit"]])
        return ratio, f"{three_digits(ratio)}x"
    if kind == "python":
        if what not in python:
            return None, "bench_python.py not run (no Python module)"
        return python[what], f"{python[what]:+.1%}"
    raise SystemExit(f"targets: unknown measure {measure}")


def python_overheads(path):
    """call -> overhead share, from bench_python.py's table ("fit  1234.5  1200.0  +2.9%")."""
    overheads = {}
    if not path:
        return overheads
    for line in open(path):
        cells = line.split()
        if len(cells) == 4 and cells[3].endswith("%"):
            overheads[cells[0]] = float(cells[3].rstrip("%")) / 100
    return overheads


def main():
    report = json.load(open(sys.argv[1]))
    machine, _, when = open(sys.argv[3]).read().strip().partition("\n")
    python = python_overheads(sys.argv[4] if len(sys.argv) > 4 else "")
    runs = runs_by_name(report)
    rows, met, missed = [], 0, 0
    for line in open(sys.argv[2]):
        if not line.strip() or line.startswith("#"):
            continue
        area, target, measure, limit, benchmarks = line.rstrip("\n").split("\t")
        value, text = figure(measure, runs, python)
        if not limit:
            verdict = "(reported)"
        elif value is None:
            verdict = "not measured"
        else:
            ok = value >= float(limit[2:]) if limit.startswith(">=") else value <= float(limit)
            verdict = "yes" if ok else "**no**"
            met, missed = met + ok, missed + (not ok)
        rows.append(f"| {area} | {target} | {text} | {benchmarks} | {verdict} |")
    print("# Benchmarks\n")
    print("Today's figure for every speed and memory target, from one run of `build/benchmarks/apathy_bench`")
    print("(Release, `scripts/build.sh`) made into this page by `scripts/benchmarks.sh`: run it again to")
    print("replace the page. Times are wall time (the mean where a benchmark repeats); the run's own output is")
    print("below the table, as printed. Earlier rounds' figures, with what changed them, are in")
    print("[BENCHMARKS_HISTORY.md](BENCHMARKS_HISTORY.md).\n")
    context = report.get("context", {})
    clock = f" at {context['mhz_per_cpu']} MHz as the benchmark library read it" if "mhz_per_cpu" in context else ""
    print(f"Machine: {machine}{clock}; {when}.\n")
    print(f"{met} targets met, {missed} not.\n")
    print("| area | target | now | benchmark | met |\n| --- | --- | --- | --- | --- |")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
