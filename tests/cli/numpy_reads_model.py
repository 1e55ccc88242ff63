"""The model file is readable with numpy alone (docs/MODEL_FORMAT.md).

Usage: numpy_reads_model.py APATHY_CLI WORKDIR
Trains a model on the built-in data with the CLI, then rebuilds a shape from the .npz arrays
with numpy only (w = W0 + M x2 u2 x3 u3) and compares it with `apathy synth`.
"""
import json
import os
import shutil
import subprocess
import sys

import numpy as np

cli, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)  # a fresh folder: apathy never replaces files
os.makedirs(work)
model_path = os.path.join(work, "model.npz")
obj_path = os.path.join(work, "synth.obj")
subprocess.run([cli, "train", "--data", "builtin", "--out", model_path], check=True, stdout=subprocess.DEVNULL)
subprocess.run([cli, "synth", "--model", model_path, "--person", "p003", "--expression", "happiness_3",
                "--out", obj_path], check=True, stdout=subprocess.DEVNULL)

archive = np.load(model_path)
header = json.loads(archive["header.json"])
assert header["format"] == "apathy-model" and header["version"] == 1, header
person = header["persons"].index("p003")
expression = header["expressions"].index("happiness_3")
core = archive["core"]  # (3N, L2, L3)
u2 = archive["person_basis"][person]
u3 = archive["expression_basis"][expression]
shape = archive["mean_shape"] + np.einsum("iab,a,b->i", core, u2, u3)

vertices = np.array([[float(x) for x in line.split()[1:4]]
                     for line in open(obj_path) if line.startswith("v ")]).ravel()
assert vertices.shape == shape.shape, (vertices.shape, shape.shape)
error = np.abs(vertices - shape).max()
assert error < 1e-9, error
faces = archive["faces"]
assert faces.shape[1] == 3 and faces.max() < shape.size // 3
apathy = archive["apathy"]
assert apathy.shape == (header["expression_rank"],)
print(f"numpy rebuilt {shape.size // 3} vertices, max difference {error:.3g}")
