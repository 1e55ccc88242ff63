"""The dataset cache is readable with numpy alone (docs/DATASET.md).

Usage: numpy_reads_cache.py APATHY_CLI WORKDIR
Writes a small built-in cohort with the CLI, trains on it (which writes .apathy-cache.npz),
then reads one shape from the cache with numpy and compares it with its OBJ file.
"""
import csv
import json
import os
import shutil
import subprocess
import sys

import numpy as np

cli, work = sys.argv[1], sys.argv[2]
data = os.path.join(work, "data")
shutil.rmtree(work, ignore_errors=True)  # a fresh folder: apathy never replaces files
os.makedirs(work)
subprocess.run([cli, "demo-data", "--out", data, "--persons", "3"], check=True, stdout=subprocess.DEVNULL)
subprocess.run([cli, "train", "--data", data, "--out", os.path.join(work, "m.npz")], check=True, stdout=subprocess.DEVNULL)

archive = np.load(os.path.join(data, ".apathy-cache.npz"))
header = json.loads(archive["header.json"])
assert header["format"] == "apathy-dataset-cache" and header["version"] == 1, header
shapes = archive["shapes"]  # (3N, P*E), column p + P*e
persons, expressions = header["persons"], header["expressions"]
assert shapes.shape[1] == len(persons) * len(expressions), shapes.shape
row = next(r for r in csv.DictReader(open(os.path.join(data, "manifest.csv"))) if r["person"] == "p001" and r["emotion"] == "happiness" and r["level"] == "3")
obj = np.array([[float(x) for x in line.split()[1:4]] for line in open(os.path.join(data, row["file"])) if line.startswith("v ")]).ravel()
column = persons.index("p001") + len(persons) * expressions.index("happiness_3")
difference = np.abs(shapes[:, column] - obj).max()
assert difference == 0, difference
assert archive["faces"].shape[1] == 3
print("numpy reads the dataset cache: p001 happiness_3 matches its OBJ exactly")
