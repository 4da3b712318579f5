# SPDX-License-Identifier: GPL-3.0-or-later
"""Reading and checking a `specsimp compare` directory: compare.json and the meshes
(OFF), heat kernel signatures (one value a line) and functional maps (Matrix Market)
it names. Every problem is an InputError with a one-line message naming the file.
The contract is in the package's doc (__init__.py)."""

import json
import os
import re
from dataclasses import dataclass, field

import numpy as np

DEFAULT_VIEW = {"azimuth": -25.0, "elevation": 15.0, "up": "y"}
NAME_RE = re.compile(r"^[A-Za-z0-9_.+-]+$")
RESERVED_NAMES = ("input", "all")
P_KINDS = ("own", "closest")


class InputError(Exception):
    """Bad input: reported as one line on stderr, exit status 1."""



@dataclass
class Shape:
    """The input mesh or one method's output, with everything drawn for it."""
    name: str                  # "input" name for the input, method name otherwise
    key: str                   # file-name part: "input" or the method name
    vertices: np.ndarray       # (n, 3) float
    faces: np.ndarray          # (m, 3) int
    eigenvalues: np.ndarray    # (k,) float, NaN where null
    hks: np.ndarray            # (n,) float
    fmaps: dict = field(default_factory=dict)   # P kind -> (r, c) array

    @property
    def label(self):
        return f"{self.name} ({len(self.vertices)} v)"


@dataclass
class Compare:
    """Everything compare.json points to, read and checked."""
    input: Shape
    methods: list
    k_eval: int
    hks_t: float
    reference_vertex: int
    view: dict


def _lines_without_comments(path):
    """Non-blank lines of a text file, comments (from '#') removed, split in tokens."""
    try:
        with open(path, "r", encoding="utf-8", errors="replace") as f:
            text = f.read()
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror or e}")
    rows = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].split()
        if line:
            rows.append(line)
    return rows


def read_off(path):
    """Reads an ASCII OFF triangle (or polygon, fan-triangulated) mesh.

    Returns (vertices (n,3) float64, faces (m,3) int64). Counts may follow "OFF" on
    the header line; comments and blank lines anywhere are skipped.
    """
    rows = _lines_without_comments(path)
    if not rows or rows[0][0] != "OFF":
        raise InputError(f"{path}: not an OFF file (expected 'OFF' header)")
    header = rows[0][1:]
    pos = 1
    if not header:
        if len(rows) < 2:
            raise InputError(f"{path}: missing the counts line")
        header, pos = rows[1], 2
    try:
        nv, nf = int(header[0]), int(header[1])
    except (ValueError, IndexError):
        raise InputError(f"{path}: bad counts line '{' '.join(header)}'")
    if nv <= 0 or nf <= 0:
        raise InputError(f"{path}: needs at least one vertex and one face")
    if len(rows) < pos + nv + nf:
        raise InputError(f"{path}: truncated ({nv} vertices and {nf} faces announced)")
    try:
        vertices = np.array([r[:3] for r in rows[pos:pos + nv]], dtype=np.float64)
    except ValueError:
        raise InputError(f"{path}: bad vertex line")
    if vertices.shape != (nv, 3) or not np.all(np.isfinite(vertices)):
        raise InputError(f"{path}: vertex lines need 3 finite coordinates")
    face_rows = rows[pos + nv:pos + nv + nf]
    try:
        if all(len(r) == 4 and r[0] == "3" for r in face_rows):   # fast path
            faces = np.array([r[1:] for r in face_rows], dtype=np.int64)
        else:
            tris = []
            for r in face_rows:
                k = int(r[0])
                if k < 3 or len(r) < k + 1:
                    raise ValueError
                idx = [int(t) for t in r[1:k + 1]]
                tris.extend((idx[0], idx[i], idx[i + 1]) for i in range(1, k - 1))
            faces = np.array(tris, dtype=np.int64).reshape(-1, 3)
    except ValueError:
        raise InputError(f"{path}: bad face line")
    if faces.min() < 0 or faces.max() >= nv:
        raise InputError(f"{path}: face index out of range 0..{nv - 1}")
    return vertices, faces


def read_values(path, count):
    """Reads one finite float per line (blank lines skipped); exactly `count` of them."""
    rows = _lines_without_comments(path)
    try:
        values = np.array([float(r[0]) for r in rows], dtype=np.float64)
    except ValueError:
        raise InputError(f"{path}: expected one number per line")
    if len(rows) and max(len(r) for r in rows) != 1:
        raise InputError(f"{path}: expected one number per line")
    if len(values) != count:
        raise InputError(f"{path}: {len(values)} values for a mesh of {count} vertices")
    if not np.all(np.isfinite(values)):
        raise InputError(f"{path}: non-finite value")
    return values


def read_fmap(path):
    """Reads a functional map C from a Matrix Market file (array or coordinate)."""
    import scipy.io
    import scipy.sparse
    try:
        m = scipy.io.mmread(path)
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror or e}")
    except Exception as e:   # scipy raises ValueError and others for bad content
        raise InputError(f"{path}: not a Matrix Market file ({e})")
    if scipy.sparse.issparse(m):
        m = m.toarray()
    m = np.asarray(m)
    if m.ndim != 2 or m.size == 0 or not np.issubdtype(m.dtype, np.number) \
            or np.iscomplexobj(m):
        raise InputError(f"{path}: expected a non-empty real matrix")
    m = m.astype(np.float64)
    if not np.all(np.isfinite(m)):
        raise InputError(f"{path}: non-finite entry")
    return m


def _get(obj, key, kind, where):
    """obj[key] checked to be of `kind` (a type or tuple of types)."""
    if not isinstance(obj, dict) or key not in obj:
        raise InputError(f"compare.json: {where}: missing \"{key}\"")
    value = obj[key]
    if not isinstance(value, kind) or isinstance(value, bool):
        raise InputError(f"compare.json: {where}.{key}: wrong type")
    return value


def _eigenvalues(obj, where):
    values = _get(obj, "eigenvalues", list, where)
    if not values or not all(v is None or (isinstance(v, (int, float))
                                           and not isinstance(v, bool)) for v in values):
        raise InputError(f"compare.json: {where}.eigenvalues: "
                         "expected a non-empty list of numbers")
    return np.array([np.nan if v is None else v for v in values], dtype=np.float64)


def _read_shape(root, entry, where, key):
    """Reads one "input" or "methods" entry of compare.json (without its C files)."""
    name = _get(entry, "name", str, where)
    vertices, faces = read_off(os.path.join(root, _get(entry, "mesh", str, where)))
    nv = _get(entry, "vertices", int, where)
    if nv != len(vertices):
        raise InputError(f"compare.json: {where}: \"vertices\" is {nv} but the mesh "
                         f"has {len(vertices)}")
    hks = read_values(os.path.join(root, _get(entry, "hks", str, where)), len(vertices))
    return Shape(name=name, key=key or name, vertices=vertices, faces=faces,
                 eigenvalues=_eigenvalues(entry, where), hks=hks)


def _view(doc):
    view = dict(DEFAULT_VIEW)
    given = doc.get("view", {})
    if not isinstance(given, dict):
        raise InputError("compare.json: \"view\" must be an object")
    for k in ("azimuth", "elevation"):
        if k in given:
            view[k] = float(_get(given, k, (int, float), "view"))
    if "up" in given:
        view["up"] = _get(given, "up", str, "view")
        if view["up"] not in ("x", "y", "z"):
            raise InputError("compare.json: view.up must be \"x\", \"y\" or \"z\"")
    return view


def load_compare(root):
    """Reads DIR/compare.json and every file it names; raises InputError if bad."""
    path = os.path.join(root, "compare.json")
    if not os.path.isdir(root):
        raise InputError(f"{root}: not a directory")
    try:
        with open(path, "r", encoding="utf-8") as f:
            doc = json.load(f)
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror or e}")
    except ValueError as e:
        raise InputError(f"{path}: malformed JSON: {e}")
    if not isinstance(doc, dict):
        raise InputError(f"{path}: expected a JSON object")

    k_eval = _get(doc, "k_eval", int, "top level")
    if k_eval <= 0:
        raise InputError("compare.json: k_eval must be positive")
    hks = _get(doc, "hks", dict, "top level")
    hks_t = float(_get(hks, "t", (int, float), "hks"))
    ref = _get(hks, "reference_vertex", int, "hks")

    shape_in = _read_shape(root, _get(doc, "input", dict, "top level"), "input", "input")
    if not 0 <= ref < len(shape_in.vertices):
        raise InputError(f"compare.json: hks.reference_vertex {ref} is not a vertex "
                         f"of the input (0..{len(shape_in.vertices) - 1})")

    methods = []
    for i, entry in enumerate(_get(doc, "methods", list, "top level")):
        where = f"methods[{i}]"
        name = _get(entry, "name", str, where)
        if not NAME_RE.match(name) or name in RESERVED_NAMES:
            raise InputError(f"compare.json: {where}: method name '{name}' cannot be "
                             "used in file names")
        if any(m.name == name for m in methods):
            raise InputError(f"compare.json: {where}: duplicate method name '{name}'")
        shape = _read_shape(root, entry, where, name)
        c_files = _get(entry, "C", dict, where)
        _get(c_files, "closest", str, where + ".C")
        for kind in P_KINDS:
            if kind in c_files:
                p = _get(c_files, kind, str, where + ".C")
                shape.fmaps[kind] = read_fmap(os.path.join(root, p))
        methods.append(shape)
    return Compare(input=shape_in, methods=methods, k_eval=k_eval, hks_t=hks_t,
                   reference_vertex=ref, view=_view(doc))
