#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Tests of scripts/specsimp_plots.py and its package (numpy/scipy/matplotlib).

    /usr/bin/python3 tests/plots_test.py [--script PATH/specsimp_plots.py]
                                         [--cli PATH/specsimp] [-v]

The script path may also come from SPECSIMP_PLOTS_SCRIPT (default
../scripts/specsimp_plots.py next to this file), the CLI from SPECSIMP_CLI (without
one, the test against `specsimp compare` is skipped).

What runs how (each drawing costs seconds, so each is made once):
  * one synthetic compare directory drawn by the script in a subprocess, the way
    `specsimp compare` runs it; every picture of that run is checked;
  * `specsimp compare` on the bunny: its coloured PLYs (written by the C++ writer)
    agree with the pictures' colour scale, log and linear;
  * the rest calls the package in this process (main(argv) for exit status and
    message, draw_compare with small renders for file sets and determinism); two
    bad-input cases also run as subprocesses, to see exactly one stderr line.
"""

import contextlib
import io
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.environ.get("SPECSIMP_PLOTS_SCRIPT",
                        os.path.join(HERE, "..", "scripts", "specsimp_plots.py"))
CLI = os.environ.get("SPECSIMP_CLI", "")
BUNNY = os.path.join(HERE, "data", "bunny.off")
PYTHON = sys.executable
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
SMALL_RENDER = 120          # render size (pixels) where renders are not looked at

sys.path.insert(0, HERE)
import plots_fixture  # noqa: E402

plots = None                # the package under test, imported in main()


def run(*args):
    """Runs the script in a subprocess; returns (exit status, stdout, stderr)."""
    p = subprocess.run([PYTHON, SCRIPT, *args], capture_output=True, text=True,
                       timeout=600)
    return p.returncode, p.stdout, p.stderr


def call(*args):
    """Runs main(argv) in this process; returns (exit status, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = plots.main(list(args))
    return code, out.getvalue(), err.getvalue()


def expected_pictures(doc):
    """Every picture the contract promises for a compare.json document."""
    names = ["fmap_all.png", "eigenvalues.png", "eigenvalue_errors.png",
             "hks_all.png", "hks_input.png"]
    for m in doc["methods"]:
        names += [f"fmap_{m['name']}_{kind}.png" for kind in ("own", "closest")
                  if kind in m["C"]]
        names.append(f"hks_{m['name']}.png")
    return names


def outputs(root):
    """The PNG and PLY files in `root`, sorted."""
    return sorted(n for n in os.listdir(root) if n.endswith((".png", ".ply")))


def png_size(path):
    """(width, height) from the IHDR chunk; fails on a bad signature."""
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == PNG_SIGNATURE, f"{path}: not a PNG"
    assert head[12:16] == b"IHDR", f"{path}: no IHDR"
    return struct.unpack(">II", head[16:24])


def read_ply(path):
    """Parses an ASCII PLY; returns (vertex property names, vertex rows, face rows)."""
    with open(path) as f:
        lines = f.read().splitlines()
    assert lines[0] == "ply" and lines[1] == "format ascii 1.0", path
    end = lines.index("end_header")
    counts, props, element = {}, [], None
    for line in lines[2:end]:
        words = line.split()
        if words[0] == "element":
            element = words[1]
            counts[element] = int(words[2])
        elif words[0] == "property" and element == "vertex":
            props.append((words[1], words[2]))
    body = lines[end + 1:]
    nv, nf = counts["vertex"], counts["face"]
    assert len(body) == nv + nf, f"{path}: {len(body)} data lines"
    vertex_rows = [line.split() for line in body[:nv]]
    face_rows = [line.split() for line in body[nv:]]
    return props, vertex_rows, face_rows


def read_bytes(root, name):
    with open(os.path.join(root, name), "rb") as f:
        return f.read()


def edit_json(root, edit):
    path = os.path.join(root, "compare.json")
    with open(path) as f:
        doc = json.load(f)
    edit(doc)
    with open(path, "w") as f:
        json.dump(doc, f)


class TempDirCase(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="specsimp_plots_test_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def assert_bad_input(self, *args, mention=None, subprocess=False):
        code, out, err = (run if subprocess else call)(*args)
        self.assertEqual(code, 1, err)
        lines = err.splitlines()
        self.assertEqual(len(lines), 1, err)
        self.assertTrue(lines[0].startswith("specsimp_plots: error: "), err)
        if mention:
            self.assertIn(mention, lines[0])


class ScriptRunTest(unittest.TestCase):
    """The synthetic tori drawn once by the script in a subprocess, at full size."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="specsimp_plots_test_")
        cls.doc = plots_fixture.make_synthetic(cls.dir)
        cls.code, cls.out, cls.err = run(cls.dir, "--timings")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def test_exit_status_and_output(self):
        self.assertEqual(self.code, 0, self.err)
        self.assertEqual(self.err, "")
        names = expected_pictures(self.doc)
        self.assertEqual(outputs(self.dir), sorted(names))  # no PLY: compare writes it
        lines = self.out.splitlines()
        self.assertEqual(lines[-1], f"specsimp_plots: wrote {len(names)} files")
        self.assertEqual(len(lines), 2 + len(self.doc["methods"]))  # a line per render
        first = "specsimp_plots: render hks_input: 2304 faces"
        self.assertTrue(lines[0].startswith(first), lines[0])

    def test_every_picture_decodes(self):
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.image
        for name in expected_pictures(self.doc):
            path = os.path.join(self.dir, name)
            w, h = png_size(path)
            self.assertTrue(400 <= w <= 2000 and 300 <= h <= 2000, (name, w, h))
            image = matplotlib.image.imread(path)
            self.assertEqual(image.shape[:2], (h, w), name)
            self.assertGreater(float(image.std()), 0.0, f"{name} is blank")


class DrawTest(TempDirCase):
    """draw_compare in this process, with small renders."""

    def test_output_is_deterministic(self):
        """Two draws of the input and "qem" (own and closest P) give the same bytes."""
        plots_fixture.make_synthetic(self.dir)
        edit_json(self.dir, lambda d: d.update(
            methods=[m for m in d["methods"] if m["name"] == "qem"]))
        first_dir = os.path.join(self.dir, "first")
        shutil.copytree(self.dir, first_dir)
        plots.draw_compare(first_dir, render_size=SMALL_RENDER)
        plots.draw_compare(self.dir, render_size=SMALL_RENDER)
        names = outputs(first_dir)
        self.assertEqual(outputs(self.dir), names)
        for n in names:
            self.assertEqual(read_bytes(self.dir, n), read_bytes(first_dir, n), n)

    def test_own_p_optional_and_polygons(self):
        """A method without "own" and an OFF file with a quad (fan-triangulated)."""
        doc = plots_fixture.make_synthetic(self.dir)
        with open(os.path.join(self.dir, "quad.off"), "w") as f:
            f.write("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n")
        with open(os.path.join(self.dir, "quad_hks.txt"), "w") as f:
            f.write("1\n2\n3\n4\n")
        quad = {"name": "quad", "mesh": "quad.off", "vertices": 4,
                "eigenvalues": [0.0, 1.0, None], "hks": "quad_hks.txt",
                "C": {"closest": doc["methods"][0]["C"]["closest"]}}
        # Only the methods without "own" (uniform and quad): the others are drawn above.
        doc["methods"] = [m for m in doc["methods"] if "own" not in m["C"]] + [quad]
        edit_json(self.dir, lambda d: d.update(methods=doc["methods"]))
        self.assertEqual(len(plots.read_off(os.path.join(self.dir, "quad.off"))[1]), 2)
        timings = []
        plots.draw_compare(self.dir, timings, render_size=SMALL_RENDER)
        self.assertEqual(outputs(self.dir), sorted(expected_pictures(doc)))
        self.assertIn(("quad", 2), [(key, faces) for key, faces, _ in timings])
        self.assertIn("fmap_quad_closest.png", outputs(self.dir))
        self.assertFalse(os.path.exists(os.path.join(self.dir, "fmap_quad_own.png")))
        self.assertFalse(os.path.exists(os.path.join(self.dir, "fmap_uniform_own.png")))

    def test_no_methods(self):
        """Only the input: its HKS pictures and the (input-only) eigenvalue plots;
        also the optional "view"."""
        plots_fixture.make_synthetic(self.dir)
        edit_json(self.dir, lambda d: d.update(methods=[], view={
            "azimuth": 180, "elevation": -10, "up": "z"}))
        plots.draw_compare(self.dir, render_size=SMALL_RENDER)
        self.assertEqual(outputs(self.dir), ["eigenvalue_errors.png", "eigenvalues.png",
                                             "hks_all.png", "hks_input.png"])


class CompareCliTest(unittest.TestCase):
    """`specsimp compare`'s PLYs (the library's PLY writer) carry the colours of the
    pictures' scale (figures.hks_norm), on the meshes the pictures draw."""

    def setUp(self):
        if not CLI or not os.access(CLI, os.X_OK):
            self.skipTest("no specsimp CLI (--cli or SPECSIMP_CLI)")
        self.dir = tempfile.mkdtemp(prefix="specsimp_plots_test_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def compare(self, script, *options):
        """Runs compare on the bunny (uniform, 1200 vertices) with SPECSIMP_PLOTS =
        `script`; returns (output directory, stderr, report.json)."""
        out = os.path.join(self.dir, "out")
        shutil.rmtree(out, ignore_errors=True)
        p = subprocess.run([CLI, "compare", BUNNY, "--target", "1200", "--methods",
                            "uniform", "--k-eval", "30", "--hks-vertex", "123",
                            "--out", out, "--quiet", *options],
                           capture_output=True, text=True, timeout=600,
                           env=dict(os.environ, SPECSIMP_PLOTS=script))
        self.assertIn(p.returncode, (0, 3), p.stderr)
        with open(os.path.join(out, "report.json")) as f:
            return out, p.stderr, json.load(f)

    def assert_ply_colours(self, out, log_scale):
        """Each hks_*.ply: the mesh drawn, coloured as the pictures colour it."""
        import numpy as np
        import matplotlib
        matplotlib.use("Agg")
        from matplotlib.colors import LogNorm
        from specsimp_plots import figures
        cmp = plots.load_compare(out)
        norm = figures.hks_norm(cmp.input.hks)
        self.assertEqual(isinstance(norm, LogNorm), log_scale)
        cmap = matplotlib.colormaps[figures.HKS_CMAP]
        for shape in [cmp.input] + cmp.methods:
            props, vrows, frows = read_ply(os.path.join(out, f"hks_{shape.key}.ply"))
            self.assertEqual(props, [("double", "x"), ("double", "y"), ("double", "z"),
                                     ("uchar", "red"), ("uchar", "green"),
                                     ("uchar", "blue")])
            xyz = np.array([[float(c) for c in r[:3]] for r in vrows])
            self.assertTrue(np.array_equal(xyz, shape.vertices), shape.key)
            faces = np.array([[int(i) for i in r[1:]] for r in frows])
            self.assertTrue(all(r[0] == "3" for r in frows))
            self.assertTrue(np.array_equal(faces, shape.faces), shape.key)
            rgb = np.array([[int(c) for c in r[3:]] for r in vrows])
            expected = np.round(cmap(figures.hks01(norm, shape.hks))[:, :3] * 255)
            self.assertTrue(np.array_equal(rgb, expected.astype(np.int64)), shape.key)
        # The input's hottest vertex has the top of viridis.
        props, vrows, _ = read_ply(os.path.join(out, "hks_input.ply"))
        hottest = int(np.argmax(cmp.input.hks))
        self.assertEqual([int(c) for c in vrows[hottest][3:]], [253, 231, 37])

    def test_bunny_plys(self):
        """The PLYs are compare's, drawn or not: the script is left out here (compare
        running it is compare_test's and package_test's); t = 0.01 gives a log colour
        scale, t = 1 a linear one."""
        missing = os.path.join(self.dir, "no_such_script.py")
        for t, log_scale in (("0.01", True), ("1", False)):
            with self.subTest(t=t):
                out, err, report = self.compare(missing, "--hks-t", t)
                self.assertFalse(report["pictures"])
                self.assertIn("pictures skipped", err)
                self.assertEqual(outputs(out), ["hks_input.ply", "hks_uniform.ply"])
                self.assert_ply_colours(out, log_scale)


class BadInputTest(TempDirCase):
    def test_missing_compare_json(self):
        self.assert_bad_input(self.dir, mention="compare.json", subprocess=True)

    def test_missing_directory(self):
        self.assert_bad_input(os.path.join(self.dir, "nope"), mention="not a directory")

    def test_malformed_json(self):
        with open(os.path.join(self.dir, "compare.json"), "w") as f:
            f.write('{"input": {"name": "x",\n')
        self.assert_bad_input(self.dir, mention="malformed JSON")

    def test_no_arguments(self):
        self.assert_bad_input(subprocess=True)

    def test_contract_violations(self):
        cases = [
            ("missing key", lambda d: d.pop("k_eval"), "k_eval"),
            ("missing closest", lambda d: d["methods"][0]["C"].pop("closest"),
             "closest"),
            ("bad name", lambda d: d["methods"][0].update(name="a/b"), "a/b"),
            ("reserved name", lambda d: d["methods"][0].update(name="input"), "input"),
            ("vertex count", lambda d: d["input"].update(vertices=7), "vertices"),
            ("reference vertex", lambda d: d["hks"].update(reference_vertex=10**6),
             "reference_vertex"),
            ("missing mesh", lambda d: d["methods"][1].update(mesh="none.off"),
             "none.off"),
            ("eigenvalues", lambda d: d["input"].update(eigenvalues=["a"]),
             "eigenvalues"),
            ("view", lambda d: d.update(view={"up": "w"}), "view.up"),
        ]
        for what, edit, mention in cases:
            with self.subTest(what):
                plots_fixture.make_synthetic(self.dir)
                edit_json(self.dir, edit)
                self.assert_bad_input(self.dir, mention=mention)

    def test_bad_data_files(self):
        cases = [
            ("qem/hks.txt", "1\n2\n", "2 values"),
            ("qem/mesh.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", "truncated"),
            ("qem/mesh.off", "PLY\n", "not an OFF"),
            ("qem/C_own.mtx", "garbage\n", "Matrix Market"),
        ]
        for name, text, mention in cases:
            with self.subTest(name):
                plots_fixture.make_synthetic(self.dir)
                with open(os.path.join(self.dir, name), "w") as f:
                    f.write(text)
                self.assert_bad_input(self.dir, mention=mention)


class StudyTest(TempDirCase):
    def write_csv(self, text):
        path = os.path.join(self.dir, "study.csv")
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_study_plot(self):
        csv_path = self.write_csv(
            "mesh,partitions,time_s,error\n"
            "bunny,8,1.5,0.02\nbunny,4,1.0,0.05\nbunny,16,2.5,\n"
            "teddy,4,3.0,0.04\nteddy,8,4.5,0.01\n")
        out = os.path.join(self.dir, "study.png")
        code, _, err = call("--study", csv_path, out, "--x", "partitions",
                            "--y", "time_s,error", "--logy", "--group", "mesh")
        self.assertEqual(code, 0, err)
        w, h = png_size(out)
        self.assertGreater(w * h, 0)

    def test_study_bad_column_and_value(self):
        csv_path = self.write_csv("a,b\n1,2\n3,x\n")
        out = os.path.join(self.dir, "s.png")
        self.assert_bad_input("--study", csv_path, out, "--x", "a", "--y", "c",
                              mention="no column 'c'")
        self.assert_bad_input("--study", csv_path, out, "--x", "a", "--y", "b",
                              mention="line 3")
        self.assert_bad_input("--study", csv_path, out, "--y", "b", mention="--x")


def main():
    global SCRIPT, CLI, plots
    argv = sys.argv[1:]
    for flag in ("--script", "--cli"):
        if flag in argv:
            i = argv.index(flag)
            if flag == "--script":
                SCRIPT = argv[i + 1]
            else:
                CLI = argv[i + 1]
            del argv[i:i + 2]
    SCRIPT = os.path.abspath(SCRIPT)
    if not os.path.isfile(SCRIPT):
        print(f"plots_test: no script at {SCRIPT}", file=sys.stderr)
        return 1
    sys.dont_write_bytecode = True
    sys.path.insert(0, os.path.dirname(SCRIPT))
    import specsimp_plots
    plots = specsimp_plots
    program = unittest.main(argv=[sys.argv[0]] + argv, exit=False)
    return 0 if program.result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
