"""The Python module's cost over the C++ calls (issue "Interop": no more than 10%).

Usage: PYTHONPATH=build/python /usr/bin/python3 benchmarks/bench_python.py build/benchmarks/apathy_bench

Times model.synthesize and model.fit on the built-in model with timeit and the C++ benchmarks of
the same calls (BM_interop_*), in three interleaved rounds (C++, then Python, three times; each
round the best of 3 repeats), and prints the best of each side with the overhead. Best against
best, and interleaved: both sides see the same machine noise (run one after the other, a drift of
the machine's speed between the two halves read as 15-20% of overhead).
"""
import json
import subprocess
import sys
import timeit

import apathy

bench = sys.argv[1]
model = apathy.train("builtin")
face = model.synthesize(person="p010", expression="surprise_4")
calls = {
    "synthesize": ("BM_interop_synth_builtin", lambda: model.synthesize(person="p012", emotion="happiness", strength=2.5)),
    "fit": ("BM_interop_fit_prop1_builtin", lambda: model.fit(face)),
}
cpp_us = {}  # microseconds (the benchmarks' unit), the best repetition of any round
python_us = {}
for _ in range(3):
    cpp = json.loads(
        subprocess.run([bench, "--benchmark_filter=BM_interop_", "--benchmark_format=json", "--benchmark_repetitions=3"],
                       check=True, capture_output=True, text=True).stdout)
    for b in cpp["benchmarks"]:
        if b.get("run_type") == "iteration":
            name = b["name"].split("/")[0]
            cpp_us[name] = min(cpp_us.get(name, float("inf")), b["real_time"])
    for name, (_, call) in calls.items():
        timer = timeit.Timer(call)
        number, _ = timer.autorange()
        python_us[name] = min(python_us.get(name, float("inf")), min(timer.repeat(repeat=3, number=number)) / number * 1e6)
print(f"{'call':<12}{'python (us)':>14}{'C++ (us)':>12}{'overhead':>10}")
for name, (cpp_name, _) in calls.items():
    print(f"{name:<12}{python_us[name]:>14.1f}{cpp_us[cpp_name]:>12.1f}{python_us[name] / cpp_us[cpp_name] - 1:>+10.1%}")
