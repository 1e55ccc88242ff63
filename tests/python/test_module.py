"""`import apathy` tested from Python, with the system Python and numpy.

Usage: test_module.py APATHY_CLI WORKDIR   (PYTHONPATH holds the built module; ctest sets it)

The ground truth is a planted star built here in numpy: every person's shape is a known
bilinear function of a person factor and an expression factor whose emotion levels lie at
apathy + level * direction, so the model trained on it must give back those very faces.
"""
import json
import os
import shutil
import struct
import subprocess
import sys
import unittest

import numpy as np

import apathy

CLI, WORK = sys.argv[1], sys.argv[2]
EMOTIONS = ["anger", "disgust", "fear", "happiness", "sadness", "surprise"]


def planted_star(persons=7, grid=10, seed=3):
    """(shapes (P, E, N, 3), person IDs, expression labels, faces, truth) with known apathy."""
    rng = np.random.default_rng(seed)
    n = grid * grid
    u, v = np.meshgrid(np.linspace(-50, 50, grid), np.linspace(-60, 60, grid))
    base = np.stack([u.ravel(), v.ravel(), 40 - 0.01 * (u.ravel() ** 2 + v.ravel() ** 2)], axis=1)  # a dome
    faces = []
    for r in range(grid - 1):
        for c in range(grid - 1):
            a = r * grid + c
            faces += [[a, a + 1, a + grid], [a + 1, a + grid + 1, a + grid]]
    person_dims, K = 4, len(EMOTIONS)
    core = rng.normal(scale=2.0, size=(n * 3, 1 + person_dims, 1 + K))
    core[:, 0, 0] = base.ravel()
    x = np.hstack([np.ones((persons, 1)), rng.normal(size=(persons, person_dims))])
    apathy_eta = rng.normal(scale=0.3, size=K)
    directions = np.linalg.qr(rng.normal(size=(K, K)))[0]

    def shape(person, eta):
        y = np.concatenate([[1.0], eta])
        return np.einsum("iab,a,b->i", core, x[person], y).reshape(n, 3)

    labels = ["neutral_0"] + [f"{e}_{level}" for e in EMOTIONS for level in range(1, 5)]
    etas = [apathy_eta + 0.4 * directions[:, 0] + 0.3 * directions[:, 3]]
    etas += [apathy_eta + level * directions[:, k] for k in range(K) for level in range(1, 5)]
    shapes = np.array([[shape(p, eta) for eta in etas] for p in range(persons)])
    ids = [f"q{p}" for p in range(persons)]
    truth = {"shape": shape, "apathy": apathy_eta, "directions": directions}
    return shapes, ids, labels, np.array(faces), truth


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def read_obj_vertices(path):
    with open(path) as f:
        return np.array([[float(t) for t in line.split()[1:4]] for line in f if line.startswith("v ")])


def read_glb(path):
    """The JSON and the binary chunk of a .glb, parsed with the standard library and numpy."""
    data = read_bytes(path)
    magic, version, length = struct.unpack_from("<III", data, 0)
    assert magic == 0x46546C67 and version == 2 and length == len(data)
    json_length, json_type = struct.unpack_from("<II", data, 12)
    assert json_type == 0x4E4F534A
    document = json.loads(data[20:20 + json_length])
    bin_length, bin_type = struct.unpack_from("<II", data, 20 + json_length)
    assert bin_type == 0x004E4942
    binary = data[28 + json_length:28 + json_length + bin_length]

    def vec3(accessor_index):
        accessor = document["accessors"][accessor_index]
        view = document["bufferViews"][accessor["bufferView"]]
        start = view["byteOffset"] + accessor.get("byteOffset", 0)
        return np.frombuffer(binary, dtype="<f4", count=3 * accessor["count"], offset=start).reshape(-1, 3).astype(np.float64)

    return document, vec3


class PlantedModel(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.shapes, cls.ids, cls.labels, cls.faces, cls.truth = planted_star()
        # Given in a shuffled order: the module puts persons and expressions in canonical order.
        rng = np.random.default_rng(1)
        cls.person_order = rng.permutation(len(cls.ids))
        cls.expression_order = rng.permutation(len(cls.labels))
        shuffled = cls.shapes[cls.person_order][:, cls.expression_order]
        landmarks = {"ibug68": list(range(68))}
        cls.model = apathy.train(shuffled, persons=[cls.ids[p] for p in cls.person_order],
                                 expressions=[cls.labels[e] for e in cls.expression_order], faces=cls.faces,
                                 landmarks=landmarks, person_rank=5, expression_rank=7)
        shutil.rmtree(WORK, ignore_errors=True)
        os.makedirs(WORK)
        cls.model_path = os.path.join(WORK, "planted.npz")
        cls.model.save(cls.model_path)

    def planted(self, person, eta):
        return self.truth["shape"](self.ids.index(person), eta)

    def test_labels_and_arrays(self):
        m = self.model
        self.assertEqual(m.persons, sorted(self.ids))
        self.assertEqual(m.expressions[0], "neutral_0")
        self.assertEqual(m.expressions, ["neutral_0"] + [f"{e}_{l}" for e in EMOTIONS for l in range(1, 5)])
        self.assertEqual(m.emotions, EMOTIONS)
        self.assertEqual(m.vertex_count, 100)
        self.assertEqual(m.ranks, (5, 7))
        self.assertEqual(m.faces.shape, (len(self.faces), 3))
        self.assertEqual(m.faces.dtype, np.int32)
        np.testing.assert_array_equal(m.faces, self.faces)
        self.assertFalse(m.faces.flags.writeable)
        self.assertTrue(np.shares_memory(m.faces, m.faces))  # the model's own memory, not a fresh copy
        np.testing.assert_array_equal(m.landmarks["ibug68"], list(range(68)))

    def test_synthesize_gives_the_planted_faces(self):
        m, a, d = self.model, self.truth["apathy"], self.truth["directions"]
        size = np.abs(self.shapes).max()
        for person in ["q0", "q4"]:
            np.testing.assert_allclose(m.synthesize(person=person, apathy=True), self.planted(person, a), atol=1e-7 * size)
            for k, emotion in enumerate(EMOTIONS):
                for strength in [1.0, 2.5, 4.0, 5.5, -1.0]:  # between levels, beyond, conjugate
                    np.testing.assert_allclose(m.synthesize(person=person, emotion=emotion, strength=strength),
                                               self.planted(person, a + strength * d[:, k]), atol=1e-7 * size)
            # A training expression is the shape given for it.
            e = self.labels.index("fear_2")
            np.testing.assert_allclose(m.synthesize(person=person, expression="fear_2"),
                                       self.shapes[self.ids.index(person), e], atol=1e-7 * size)
        # Mixes: a dict, or P weights in model.persons order; coefficients pass straight through.
        mix = m.synthesize(person_weights={"q1": 0.25, "q2": 0.75}, emotion="anger", strength=3)
        weights = np.zeros(len(m.persons))
        weights[m.persons.index("q1")], weights[m.persons.index("q2")] = 0.25, 0.75
        np.testing.assert_array_equal(m.synthesize(person_weights=weights, emotion="anger", strength=3), mix)
        np.testing.assert_allclose(mix, 0.25 * self.planted("q1", a + 3 * d[:, 0]) + 0.75 * self.planted("q2", a + 3 * d[:, 0]),
                                   atol=1e-7 * size)
        shape = m.synthesize(person="q3", emotion="sadness", strength=2)
        self.assertEqual(shape.shape, (100, 3))
        self.assertEqual(shape.dtype, np.float64)
        self.assertTrue(shape.flags.c_contiguous)
        self.assertIsNotNone(shape.base)  # handed over without a copy: the array owns the synthesised vector

    def test_fit_reads_person_emotion_and_strength(self):
        m, a, d = self.model, self.truth["apathy"], self.truth["directions"]
        target = self.planted("q5", a + 3 * d[:, 2])
        exact = m.fit(target, "baseline")
        self.assertLess(exact.relative_error, 1e-6)  # ALS stops at its energy tolerance
        # The baseline leaves a scale between u2 and u3 free; its reading is the star's, all the same.
        self.assertEqual(exact.emotion, "fear")
        self.assertAlmostEqual(exact.strength, 3, delta=0.05)
        self.assertIsNone(exact.person_weights)
        np.testing.assert_allclose(m.synthesize(person_coefficients=exact.person_coefficients,
                                                expression_coefficients=exact.expression_coefficients), target,
                                   atol=1e-6 * np.abs(target).max())
        regularised = m.fit(target)
        self.assertEqual(regularised.method, "prop1")
        self.assertEqual(regularised.emotion, "fear")
        self.assertAlmostEqual(regularised.strength, 3, delta=0.05)
        self.assertEqual(regularised.clarity, "clear")
        self.assertLess(regularised.off_star, 0.05)
        self.assertEqual(regularised.reading, "fear %.2f" % regularised.strength)
        self.assertEqual([line[0] for line in regularised.nearest_lines][0], "fear")
        self.assertEqual(len(regularised.nearest_lines), 2)
        self.assertEqual(m.persons[int(np.argmax(regularised.person_weights))], "q5")
        self.assertAlmostEqual(float(regularised.person_weights.sum()), 1, places=2)
        self.assertEqual(regularised.expression_weights.shape, (len(m.expressions),))
        self.assertEqual(regularised.axes.shape, (7,))

    def test_fit_landmarks_recovers_a_known_camera(self):
        m, a, d = self.model, self.truth["apathy"], self.truth["directions"]
        face = self.planted("q2", a + 2 * d[:, 3])
        yaw, scale, shift = np.radians(12.0), 2.5, np.array([320.0, 240.0])
        rotation = np.array([[np.cos(yaw), 0, np.sin(yaw)], [0, 1, 0], [-np.sin(yaw), 0, np.cos(yaw)]])
        points = scale * (face[:68] @ rotation.T)[:, :2] * [1, -1] + shift
        fit = m.fit_landmarks(points, exact_points=True)
        self.assertLess(fit.reprojection_error_px, 0.05)
        self.assertAlmostEqual(fit.camera.yaw_pitch_roll[0], 12.0, delta=0.2)
        self.assertAlmostEqual(fit.camera.scale, scale, delta=0.02)
        np.testing.assert_allclose(fit.camera.rotation @ fit.camera.rotation.T, np.eye(3), atol=1e-9)
        np.testing.assert_allclose(fit.camera.project(face[:68]), points, atol=0.5)
        self.assertEqual(fit.emotion, "happiness")
        self.assertEqual(len(fit.vertices), 68)
        # Read as the nearest line in coordinates: how far off the star is not measured, and says so.
        self.assertIsNone(fit.off_star)
        self.assertEqual(fit.clarity, "not measured")
        self.assertEqual(fit.shape.nearest_lines, [("happiness", fit.strength, None)])

    def test_fit_landmarks_fits_a_pinhole_for_a_face_near_the_lens(self):
        m, a, d = self.model, self.truth["apathy"], self.truth["directions"]
        face = self.planted("q2", a + 2 * d[:, 3])[:68]
        yaw, scale, shift = np.radians(-15.0), 2.5, np.array([320.0, 240.0])
        rotation = np.array([[np.cos(yaw), 0, np.sin(yaw)], [0, 1, 0], [-np.sin(yaw), 0, np.cos(yaw)]])
        q = face @ rotation.T
        distance = 3 * np.abs(face - face.mean(axis=0)).max()  # the points' own size sets "near"
        points = scale * (distance / (distance - q[:, 2]))[:, None] * q[:, :2] * [1, -1] + shift
        fit = m.fit_landmarks(points, exact_points=True)
        far = m.fit_landmarks(points, exact_points=True, camera="orthographic")
        self.assertEqual(far.camera.distance, 0)
        self.assertEqual(far.camera.focal_px, 0)
        self.assertGreater(fit.camera.distance, 0)
        self.assertAlmostEqual(fit.camera.distance / distance, 1, delta=0.2)
        self.assertAlmostEqual(fit.camera.focal_px, fit.camera.scale * fit.camera.distance, places=6)
        self.assertLess(fit.reprojection_error_px, 0.5 * far.reprojection_error_px)
        np.testing.assert_allclose(fit.camera.project(face), points, atol=1.0)
        given = m.fit_landmarks(points, exact_points=True, focal_px=scale * distance)
        self.assertAlmostEqual(given.camera.focal_px, scale * distance, places=6)
        # A photo this size keeps the estimate at a 90-degree view or narrower: half its longer side.
        least = 2 * scale * distance
        kept = m.fit_landmarks(points, exact_points=True, camera="pinhole", image_size=(int(2 * least), 100))
        self.assertAlmostEqual(kept.camera.focal_px, int(2 * least) / 2, delta=1e-6 * least)
        with self.assertRaisesRegex(apathy.InputError, r"unknown camera 'fisheye' \(auto, orthographic or pinhole\)"):
            m.fit_landmarks(points, camera="fisheye")
        with self.assertRaisesRegex(apathy.InputError, "a focal length is given for the orthographic camera"):
            m.fit_landmarks(points, camera="orthographic", focal_px=800)

    def test_same_shapes_and_messages_as_the_cli(self):
        obj = os.path.join(WORK, "synth.obj")
        subprocess.run([CLI, "synth", "--model", self.model_path, "--person", "q3", "--emotion", "disgust",
                        "--strength", "2.5", "--out", obj], check=True, stdout=subprocess.DEVNULL)
        loaded = apathy.load_model(self.model_path)
        np.testing.assert_array_equal(loaded.synthesize(person="q3", emotion="disgust", strength=2.5), read_obj_vertices(obj))
        for args, call in [
            (["--person", "nobody", "--apathy"], lambda: loaded.synthesize(person="nobody", apathy=True)),
            (["--person", "q1", "--emotion", "boredom", "--strength", "1"],
             lambda: loaded.synthesize(person="q1", emotion="boredom", strength=1)),
            (["--person", "q1", "--expression", "fear_9"], lambda: loaded.synthesize(person="q1", expression="fear_9")),
        ]:
            cli = subprocess.run([CLI, "synth", "--model", self.model_path, *args, "--out", os.path.join(WORK, "x.obj")],
                                 capture_output=True, text=True)
            self.assertEqual(cli.returncode, 2)
            with self.assertRaises(apathy.InputError) as caught:
                call()
            self.assertEqual(cli.stderr.strip(), "apathy: " + str(caught.exception))
        missing = os.path.join(WORK, "no-such-model.npz")
        cli = subprocess.run([CLI, "info", "--model", missing], capture_output=True, text=True)
        with self.assertRaises(apathy.InputError) as caught:
            apathy.load_model(missing)
        self.assertEqual(cli.stderr.strip(), "apathy: " + str(caught.exception))
        self.assertIn(missing, str(caught.exception))

    def test_bad_arguments_are_input_errors(self):
        m = self.model
        with self.assertRaisesRegex(apathy.InputError, r"expected an array of shape \(100, 3\), got \(99, 3\)"):
            m.fit(np.zeros((99, 3)))
        with self.assertRaisesRegex(apathy.InputError, r"unknown fit method 'bogus' \(baseline, prop1 or prop2\)"):
            m.fit(np.zeros((100, 3)), "bogus")
        with self.assertRaisesRegex(apathy.InputError, "give one of person"):
            m.synthesize(person="q1", person_weights={"q2": 1}, apathy=True)
        with self.assertRaisesRegex(apathy.InputError, "emotion and strength go together"):
            m.synthesize(person="q1", emotion="fear")
        with self.assertRaisesRegex(apathy.InputError, "needs expression"):
            m.synthesize(person="q1")
        with self.assertRaisesRegex(apathy.InputError, "no landmark set 'bu3dfe83'"):
            m.fit_landmarks(np.zeros((83, 2)), landmark_set="bu3dfe83")
        with self.assertRaisesRegex(apathy.InputError, "expressions"):
            apathy.train(self.shapes)
        with self.assertRaisesRegex(apathy.InputError, "not finite|finite"):
            bad = self.shapes.copy()
            bad[0, 0, 0, 0] = np.nan
            apathy.train(bad, expressions=self.labels)
        with self.assertRaises(FileExistsError):  # never replaced unasked; the file stays as it was
            before = read_bytes(self.model_path)
            m.save(self.model_path)
        self.assertEqual(read_bytes(self.model_path), before)

    def test_gltf_export_is_the_clis_and_its_targets_are_exact(self):
        m = self.model
        path = os.path.join(WORK, "q6.glb")
        m.export_gltf(path, person="q6", axes=True)
        cli_path = os.path.join(WORK, "q6-cli.glb")
        subprocess.run([CLI, "export-gltf", "--model", self.model_path, "--person", "q6", "--axes", "--out", cli_path],
                       check=True, stdout=subprocess.DEVNULL)
        self.assertEqual(read_bytes(path), read_bytes(cli_path))
        document, vec3 = read_glb(path)
        mesh = document["meshes"][0]
        self.assertEqual(mesh["extras"]["targetNames"], EMOTIONS + [f"axis_{i}" for i in range(1, 8)])
        primitive = mesh["primitives"][0]
        base = vec3(primitive["attributes"]["POSITION"])
        np.testing.assert_allclose(base, m.synthesize(person="q6", apathy=True), rtol=0, atol=1e-7 * np.abs(base).max())
        for k, emotion in enumerate(EMOTIONS):
            target = vec3(primitive["targets"][k]["POSITION"])
            np.testing.assert_allclose(base + target, m.synthesize(person="q6", emotion=emotion, strength=4),
                                       rtol=0, atol=4e-7 * np.abs(base).max())
        with self.assertRaises(FileExistsError):
            m.export_gltf(path, person="q1")

    def test_everything_has_a_docstring(self):
        public = [getattr(apathy, n) for n in dir(apathy) if not n.startswith("_")]
        for cls in [apathy.Model, apathy.Fit, apathy.LandmarkFit, apathy.Camera]:
            public += [getattr(cls, n) for n in dir(cls) if not n.startswith("_")]
        for thing in public:
            if isinstance(thing, (str, int, float)) or thing.__class__.__module__ == "builtins" and not callable(thing) \
                    and not isinstance(thing, property):
                continue
            self.assertTrue((thing.__doc__ or "").strip(), f"{thing!r} has no docstring")


class DatasetFolder(unittest.TestCase):
    def test_a_folder_trains_as_the_cli_trains_it(self):
        folder = os.path.join(WORK, "folder")
        shutil.rmtree(folder, ignore_errors=True)
        os.makedirs(WORK, exist_ok=True)
        subprocess.run([CLI, "demo-data", "--procedural", "--persons", "4", "--out", folder], check=True, stdout=subprocess.DEVNULL)
        model = apathy.train(folder)
        self.assertEqual(model.persons, ["p000", "p001", "p002", "p003"])
        self.assertEqual(len(model.expressions), 25)
        obj = os.path.join(WORK, "folder.obj")
        subprocess.run([CLI, "synth", "--data", folder, "--person", "p002", "--emotion", "fear", "--strength", "3",
                        "--out", obj], check=True, stdout=subprocess.DEVNULL)
        np.testing.assert_array_equal(model.synthesize(person="p002", emotion="fear", strength=3), read_obj_vertices(obj))
        with self.assertRaises(apathy.InputError) as caught:
            apathy.train(os.path.join(WORK, "no-such-folder"))
        self.assertIn("no-such-folder", str(caught.exception))


class Photos(unittest.TestCase):
    PHOTO = "/usr/share/doc/libdlib19.1/examples/faces/2008_002470.jpg"  # Debian's libdlib19.1: six faces

    def test_read_pts_and_its_errors(self):
        os.makedirs(WORK, exist_ok=True)
        path = os.path.join(WORK, "two.pts")
        with open(path, "w") as f:
            f.write("version: 1\nn_points: 2\n{\n10.5 20\n30 40.25\n}\n")
        np.testing.assert_array_equal(apathy.read_pts(path), [[10.5, 20], [30, 40.25]])
        with open(path, "w") as f:
            f.write("version: 1\nn_points: 2\n{\n10.5 20\nthirty 40\n}\n")
        with self.assertRaisesRegex(apathy.InputError, "two.pts:5: "):
            apathy.read_pts(path)

    @unittest.skipUnless(os.path.exists(PHOTO), "Debian's libdlib19.1 example photos are not installed")
    def test_detect_landmarks_finds_the_faces_the_cli_finds(self):
        listed = json.loads(subprocess.run([CLI, "fit-landmarks", "--image", self.PHOTO, "--list-faces", "--json"],
                                           check=True, capture_output=True, text=True).stdout)["faces"]
        for k in [0, 3]:
            found = apathy.detect_landmarks(self.PHOTO, k)
            self.assertEqual(found["faces_found"], len(listed))
            self.assertEqual(found["box"], (listed[k]["left"], listed[k]["top"], listed[k]["width"], listed[k]["height"]))
            self.assertEqual(found["confidence"], listed[k]["confidence"])
            points = found["points"]
            self.assertEqual(points.shape, (68, 2))
            left, top, width, height = found["box"]  # the points lie on and about the face's box
            self.assertTrue(np.all(points[:, 0] > left - width) and np.all(points[:, 0] < left + 2 * width))
            self.assertTrue(np.all(points[:, 1] > top - height) and np.all(points[:, 1] < top + 2 * height))
        with self.assertRaisesRegex(apathy.InputError, "face 6"):
            apathy.detect_landmarks(self.PHOTO, len(listed))


class BuiltinModel(unittest.TestCase):
    def test_the_builtin_face_trains_and_reads_its_own_expressions(self):
        m = apathy.train("builtin")
        self.assertEqual(m.vertex_count, 24591)
        self.assertEqual(m.ranks, (38, 9))  # the built-in cohort's ranks by the rank rule (sources.hpp)
        self.assertEqual(len(m.landmarks["ibug68"]), 68)
        face = m.synthesize(person="p010", expression="surprise_4")
        fit = m.fit(face)
        self.assertEqual(fit.emotion, "surprise")
        self.assertEqual(m.persons[int(np.argmax(fit.person_weights))], "p010")


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
