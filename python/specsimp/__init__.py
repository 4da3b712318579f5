# SPDX-License-Identifier: GPL-3.0-or-later
"""specsimp: spectrum-preserving triangle mesh simplification (numpy in, numpy/scipy out).

Meshes are a pair (V, F): V an n x 3 array of vertex positions, F an m x 3 array of
0-based vertex indices per triangle (counter-clockwise seen from outside). Inputs may
have any real numeric dtype and any memory layout (C or Fortran order, strided views):
each is checked, then converted once into the library's matrices. Outputs are float64
positions, int32 faces and scipy.sparse.csr_matrix operators.

Scale: every function works on the mesh scaled to surface area 1 unless told otherwise
(unit_area=True, the default of laplacian(), eigs() and heat_kernel_signature();
evaluate() and functional_map() always do, as their metrics are defined so). Eigenpairs
returned by eigs() carry their scale (Eigenpairs.unit_area), and a function given
eigenpairs checks that they are M-orthonormal eigenpairs of the mesh at its own scale.

Errors raise InputError, ParameterError or NumericalError (ValueError / RuntimeError
subclasses) with the library's message. simplify() releases the GIL while it works;
Ctrl-C stops it with KeyboardInterrupt at the engine's next collapse or trial.
"""

import json
import os
import warnings

import numpy as np
import scipy.sparse

from . import _arrays
from ._errors import Cancelled, Error, InputError, NumericalError, ParameterError
from . import _specsimp

__all__ = [
    "Cancelled", "Eigenpairs", "Error", "Hierarchy", "InputError", "Level", "NumericalError",
    "OPTIONS", "ParameterError", "Result",
    "eigs", "evaluate", "functional_map", "heat_kernel_signature", "laplacian",
    "prolongation", "read_matrix_market", "read_mesh", "repair", "simplify",
    "simplify_dataset", "simplify_hierarchy", "version",
    "write_matrix_market", "write_mesh",
]

METHODS = tuple(m["name"] for m in _specsimp.methods())


def version():
    """The version of the libspecsimp the module runs with."""
    return _specsimp.version()


def read_mesh(path, attributes=False):
    """Reads a triangle mesh (.obj .off .ply .stl) as (V, F): float64 n x 3 and int32
    m x 3. Polygons are fan-triangulated and unreferenced vertices dropped, as the CLI
    reads. Raises InputError.

    attributes=True: returns (V, F, attributes), attributes a dict name -> array with a
    row per vertex of V, in the file's storage dtype (uint8 colours stay uint8): PLY's
    vertex properties ("color" (n, 3) or (n, 4) from red, green, blue [, alpha];
    "normal" (n, 3) from nx, ny, nz; "texcoord" (n, 2) from u, v or s, t; any other
    property (n,) by its name), OBJ's vt ("texcoord") and vn ("normal") when every
    corner of a vertex names the same one. What the file has but is not carried (an OBJ
    seam, a PLY property with a non-finite value) is said in a warning (warnings.warn),
    one per attribute."""
    if not attributes:
        return _specsimp.read_mesh(_arrays.path(path), False)
    V, F, items, dropped = _specsimp.read_mesh(_arrays.path(path), True)
    for note in dropped:
        warnings.warn(f"specsimp: {os.fsdecode(path)}: {note}", stacklevel=2)
    return V, F, _arrays.attributes_dict(items)


def write_mesh(path, V, F, attributes=None):
    """Writes (V, F) to .obj, .off or .ply (by extension; 17 significant digits),
    atomically, exactly as the CLI writes its output mesh. Raises InputError.

    attributes: a dict name -> array (n,) or (n, c), as read_mesh(attributes=True)
    returns; written as far as the format holds them: PLY every one (a property per
    column, of the array's dtype: uint8 as uchar, float32 as float, ...; a colour as red,
    green, blue [, alpha], a normal as nx, ny, nz, a texcoord as s, t), OBJ "texcoord"
    and "normal" (vt, vn), OFF none."""
    V, F = _arrays.mesh(V, F)
    _specsimp.write_mesh(_arrays.path(path), V, F, _arrays.attributes(attributes, V.shape[0]))


NONORIENTABLE = ("refuse", "cut", "drop")


def _nonorientable(value, split_nonmanifold):
    """The checked nonorientable keyword; None: "cut" with split_nonmanifold (as the CLI's
    --repair), else "refuse"."""
    if value is None:
        return "cut" if split_nonmanifold else "refuse"
    if value not in NONORIENTABLE:
        raise ParameterError(
            f"nonorientable: expected one of {', '.join(NONORIENTABLE)}, got {value!r}")
    return value


def repair(V, F, split_nonmanifold=False, nonorientable=None):
    """The library's repair_mesh: removes degenerate and duplicate faces, merges
    coincident vertices (where that stays manifold), splits non-manifold vertices (fans
    meeting at a vertex), orients every component consistently, drops unreferenced
    vertices; with split_nonmanifold=True also splits non-manifold edges.
    nonorientable says what is done with a component that cannot be oriented (a
    Moebius strip): "refuse" (left as it is, info["orientable"] False), "cut" (cut open
    along a seam: manifold and oriented, new boundary) or "drop" (removed); None: "cut"
    with split_nonmanifold=True (the CLI's --repair), else "refuse".
    Returns (V, F, info): info is a dict of the counts of each repair, "orientable",
    "first_non_orientable_component" / "_faces" / "_face" (-1, 0, -1 when none),
    "zero_area_faces", "changed", "summary" (one line), "old_to_new" (int32 array: input
    vertex -> output vertex, -1 removed) and "face_origin" (output face -> input face)."""
    V, F = _arrays.mesh(V, F)
    split_nonmanifold = bool(split_nonmanifold)
    return _specsimp.repair(V, F, split_nonmanifold,
                            _nonorientable(nonorientable, split_nonmanifold))


def _csr(parts):
    data, indices, indptr, shape = parts
    return scipy.sparse.csr_matrix((data, indices, indptr), shape=shape)


def _csr_parts(P, rows, cols, name="P"):
    if not scipy.sparse.issparse(P):
        P = np.asarray(P)
        if P.dtype.kind not in "iuf" or P.ndim != 2:
            raise InputError(f"{name}: expected a 2-d sparse or dense real matrix")
        if P.dtype.kind == "f" and P.dtype.itemsize > 8:
            with np.errstate(over="ignore"):  # scipy.sparse has no long double
                P = P.astype(np.float64)
    P = scipy.sparse.csr_matrix(P)
    if P.shape != (rows, cols):
        raise InputError(f"{name}: expected shape ({rows}, {cols}), got {P.shape}")
    if P.dtype.kind not in "iuf":
        raise InputError(f"{name}: expected real entries, got dtype {P.dtype}")
    data = P.data.astype(np.float64, copy=False)  # checked as the library gets it
    if not np.isfinite(data).all():
        raise InputError(f"{name}: an entry is not finite")
    return (data, P.indices.astype(np.int32, copy=False),
            P.indptr.astype(np.int32, copy=False))


def write_matrix_market(path, P):
    """Writes a sparse matrix as the CLI's --P does (Matrix Market coordinate real
    general, 1-based, 17 significant digits), atomically."""
    P = scipy.sparse.csr_matrix(P)
    data, indices, indptr = _csr_parts(P, *P.shape)
    _specsimp.write_matrix_market(_arrays.path(path), data, indices, indptr, *P.shape)


def read_matrix_market(path):
    """Reads a Matrix Market coordinate real matrix as a scipy.sparse.csr_matrix."""
    return _csr(_specsimp.read_matrix_market(_arrays.path(path)))


class Result:
    """What simplify() returns.

    V       m x 3 float64 positions of the simplified mesh
    F       int32 triangles of the simplified mesh
    P       scipy.sparse.csr_matrix, m x n: the projection from the (prepared) input's
            vertices to the output's (rows sum to 1); f_coarse = P @ f_fine
    report  dict, the content of the CLI's `simplify --report` JSON ("input" and
            "output" are None: there are no files); report["plan"] is the plan that
            ran (SimplifyPlan: partitions, levels with their targets and k, global
            stage), report["levels"] what each level did
    input_V, input_F  the input as simplified: after the automatic repairs the CLI
            makes too (identical to the given arrays for a clean mesh); P's columns
            are its vertices
    old_to_new  int32, given vertex -> input_V vertex (-1: removed by the repairs)
    attributes  dict name -> array, the given attributes carried to the output's vertices
            (empty without): see simplify()
    kept    int32, the output index (row of V and of P) of each vertex of keep=, in the
            order given (empty without keep=); V[kept[i]] is the given V[keep[i]]
    """

    def __init__(self, V, F, P, report, input_V, input_F, old_to_new, attributes=None,
                 kept=None):
        self.V, self.F, self.P, self.report = V, F, P, report
        self.input_V, self.input_F, self.old_to_new = input_V, input_F, old_to_new
        self.attributes = {} if attributes is None else attributes
        self.kept = np.zeros(0, np.int32) if kept is None else kept

    def __repr__(self):
        return (f"specsimp.Result({self.input_V.shape[0]} -> {self.V.shape[0]} vertices, "
                f"reached_target={self.report['reached_target']})")


class Level:
    """One level of a Hierarchy.

    V, F    the level's mesh (float64 positions, int32 triangles)
    P       scipy.sparse.csr_matrix, level x input: from the (prepared) input's vertices
    P_step  scipy.sparse.csr_matrix, level x (level before): from the level before's
            vertices (the input's for the first), so that P == P_step @ previous.P
    target  the vertex count asked for; reached_target whether the level has it
    metrics dict of the level's evaluation against the input (evaluate=True), or None
    attributes  dict name -> array, the given attributes carried to the level (as Result's)
    kept    int32, the level's vertex of each keep= vertex, in the order given
    """

    def __init__(self, V, F, P, P_step, target, reached_target, metrics, attributes, kept):
        self.V, self.F, self.P, self.P_step = V, F, P, P_step
        self.target, self.reached_target, self.metrics = target, reached_target, metrics
        self.attributes, self.kept = attributes, kept

    def __repr__(self):
        return f"specsimp.Level({self.V.shape[0]} vertices, target {self.target})"


class Hierarchy:
    """What simplify_hierarchy() returns.

    levels  list of Level, finest first (the last is the coarsest)
    report  dict, the CLI's `simplify --levels ... --report` JSON: the run's plan and
            levels of partitions, and report["hierarchy"] (per level: target, vertices,
            metrics)
    input_V, input_F, old_to_new  as in Result
    """

    def __init__(self, levels, report, input_V, input_F, old_to_new):
        self.levels, self.report = levels, report
        self.input_V, self.input_F, self.old_to_new = input_V, input_F, old_to_new

    def __len__(self):
        return len(self.levels)

    def __getitem__(self, i):
        return self.levels[i]

    def prolongation(self, i):
        """The multigrid prolongation from level i to the level before (the input for
        level 0): scipy.sparse.csr_matrix, #(level before) x #(level i), see
        specsimp.prolongation()."""
        if not 0 <= i < len(self.levels):
            raise ParameterError(f"prolongation: level {i!r} is not in 0..{len(self.levels) - 1}")
        fine = (self.input_V, self.input_F) if i == 0 else (self.levels[i - 1].V,
                                                             self.levels[i - 1].F)
        return prolongation(self.levels[i].V, self.levels[i].F, *fine)

    def __repr__(self):
        counts = " -> ".join(str(l.V.shape[0]) for l in self.levels)
        return f"specsimp.Hierarchy({self.input_V.shape[0]} -> {counts} vertices)"


def prolongation(Vc, Fc, V, F):
    """The prolongation from the coarse mesh (Vc, Fc) to the fine one (V, F), as a
    multigrid solver interpolates: scipy.sparse.csr_matrix, #fine x #coarse, row j the
    barycentric coordinates of the point of the coarse surface closest to fine vertex j
    (exact for functions linear on the coarse triangles). For a hierarchy's levels:
    Hierarchy.prolongation(i). A level's P_step transposed is no such interpolation (a
    fine vertex holds only the coarse vertex it was merged into)."""
    Vc, Fc = _arrays.mesh(Vc, Fc)
    V, F = _arrays.mesh(V, F)
    return _csr(_specsimp.prolongation(Vc, Fc, V, F))


def _check_range(name, value, lo, hi, kind=int, open_low=False, open_high=False):
    """The CLI's range check of an argument that is not one of simplify()'s options (k of
    eigs(), a vertex index), as ParameterError."""
    value = _checked_type(name, value, kind)
    if lo is None:
        return value
    below = value <= lo if open_low else value < lo
    above = value >= hi if open_high else value > hi
    if below or above:
        brackets = ("(" if open_low else "[", ")" if open_high else "]")
        raise ParameterError(f"{name}: expected a value in {brackets[0]}{lo}, {hi}{brackets[1]},"
                             f" got {value!r}")
    return value


def _checked_type(name, value, kind):
    """value as `kind` (int, float or bool), refusing what is not of that kind (a bool for
    a number, a string, a long double that overflows) with ParameterError."""
    if kind is bool:
        return bool(value)
    if kind is int:
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
            raise ParameterError(f"{name}: expected an integer, got {value!r}")
        return int(value)
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ParameterError(f"{name}: expected a number, got {value!r}")
    try:  # finite as the library gets it: a long double or a large int may overflow
        number = float(value)
    except OverflowError:
        number = float("inf")
    if not np.isfinite(number):
        raise ParameterError(f"{name}: expected a finite number, got {value!r}")
    return number


# simplify()'s options: the library's table (include/specsimp/options.h), one dict per
# option: key (the keyword), flag (the CLI's), type, default (None: automatic), range,
# choices, help, automatic_help, methods (those that read it; empty: all).
OPTIONS = tuple(_specsimp.option_table())
_OPTION = {o["key"]: o for o in OPTIONS}
# The keywords simplify() takes besides the options of the table.
_POSITIONAL = ("target", "ratio", "method", "k", "threads")


def _option_value(spec, value):
    """A keyword's value converted to the type the library checks (None: automatic)."""
    name, kind = spec["key"], spec["type"]
    if value is None:
        return None
    if kind == "flag":
        return bool(value)
    if kind == "choice":
        if not isinstance(value, str):
            raise ParameterError(f"{name}: expected one of {', '.join(spec['choices'])}, "
                                 f"got {value!r}")
        return value
    if kind == "real_list":
        try:
            items = list(value)
        except TypeError:
            raise ParameterError(f"{name}: expected a sequence of numbers, got {value!r}") from None
        return [_checked_type(name, a, float) for a in items]
    return _checked_type(name, value, int if kind == "integer" else float)


def _keep_indices(keep, num_vertices):
    """simplify()'s keep= as a list of vertex indices of V (ParameterError otherwise)."""
    if keep is None:
        return []
    try:
        arr = np.asarray(keep)
    except (ValueError, TypeError):
        arr = None
    if arr is not None and arr.ndim == 1 and arr.size == 0:
        return []
    if arr is None or arr.ndim != 1 or arr.dtype.kind not in "iu":
        raise ParameterError(f"keep: expected a sequence of integer vertex indices, got {keep!r}")
    outside = (arr < 0) | (arr >= num_vertices)
    if outside.any():  # as the library says it
        raise ParameterError(f"keep: vertex {int(arr[outside][0])} is out of range "
                             f"[0, {num_vertices})")
    return [int(v) for v in arr]


def simplify(V, F, target=None, ratio=None, method="fast", k=None, threads=None, *,
             keep=None, split_nonmanifold=False, nonorientable=None, eval_k=100, evaluate=True,
             progress=None, attributes=None, **options):
    """Simplifies (V, F) to `target` vertices (or `ratio` of them), preserving the
    Laplace-Beltrami spectrum; returns a Result (.V, .F, .P, .report).

    Does what `specsimp simplify` does with the same options (defaults identical): the
    input is first repaired as the CLI repairs what it reads (repair() with default
    options; split_nonmanifold=True is --repair, nonorientable as in repair():
    nonorientable="drop" is --drop-nonorientable) and refused if it is non-manifold,
    not orientable or has a vertex with only zero-area faces (InputError); a warning
    (warnings.warn) says what was repaired. With evaluate=True (the CLI's default) the
    result is evaluated against the input with eval_k eigenvectors, and report["metrics"]
    holds CL, CD, levd and the errors. When the target cannot be reached (the CLI
    exits 3) the result is returned with a UserWarning saying how far it got and why
    (report["reached_target"] is False, report["message"] the reason).

    keep: vertex indices of V (array_like of integers; `--keep FILE` of the CLI) that
    survive, never removed nor moved (their rows of P are their own columns' unit
    vectors); Result.kept gives their indices in the output, in the order given. An
    index given twice is kept once; more vertices than the target is a ParameterError.

    The other keywords are the library's simplify options (specsimp.OPTIONS, listed
    below): each takes a value of its type in its range (ParameterError otherwise);
    None leaves an option marked automatic to the library, which chooses it per mesh
    and method. threads=None or 0: all cores (capped at the machine's).

    progress: a callable receiving (phase, fraction) on the calling thread ("preparing",
    "partitioning", "collapsing", "global stage", "finishing"; fraction in [0, 1]);
    returning False cancels (Cancelled). Ctrl-C raises KeyboardInterrupt (looked for at
    every progress call, every 0.2 s while the engines collapse; the run stops at the
    engine's next collapse or trial); nothing is left half-done (the inputs are never
    modified). The evaluation (evaluate=True) is not interruptible.

    attributes: per-vertex attributes of (V, F) to carry to the output, a dict name ->
    array (n,) or (n, c) (read_mesh(path, attributes=True) returns such a dict):
    Result.attributes holds them on the output's vertices, P @ values after the repairs'
    renumbering (a merged vertex keeps the values of the first of those merged), in the
    given dtype. "normal" is renormalised to unit length; "color" is clamped to [0, 1]
    (floats) or its dtype's range; integer dtypes are rounded (64-bit integers come back
    as int32 or uint32).
    """
    V, F = _arrays.mesh(V, F)
    keep = _keep_indices(keep, V.shape[0])
    if (target is None) == (ratio is None):
        raise ParameterError("give target or ratio (one of them)")
    (Vc, Fc, P_parts, report, Vin, Fin, old_to_new, carried, kept, _) = _run(
        "simplify", V, F, dict(options, target=target, ratio=ratio, method=method, k=k,
                               threads=threads), keep, [], [], progress, split_nonmanifold,
        nonorientable, evaluate, eval_k, attributes)
    return Result(Vc, Fc, _csr(P_parts), report, Vin, Fin, old_to_new,
                  _arrays.attributes_dict(carried), kept)


def _checked_options(caller, options):
    """The simplify options of a call (the table's keys, target, ratio, method, k,
    threads) checked and converted for the library; an unknown keyword is a TypeError."""
    named = ("target", "ratio", "method", "k", "threads")
    unknown = sorted(set(options) - set(_OPTION) - set(named))
    if unknown:  # as Python says it of any function, with the keywords there are
        raise TypeError(f"{caller}() got an unexpected keyword argument {unknown[0]!r} "
                        f"(options: {', '.join(o['key'] for o in OPTIONS)})")
    threads = options["threads"]
    threads = _checked_type("threads", 0 if threads is None else threads, int)
    cores = os.cpu_count() or 1
    if threads > cores:
        warnings.warn(f"threads={threads} is more than the {cores} cores; using {cores}")
        threads = cores
    options = dict(options, threads=threads)
    opts = {key: _option_value(_OPTION[key], value) for key, value in options.items()}
    return opts


def _run(caller, V, F, options, keep, level_vertices, level_ratios, progress,
         split_nonmanifold, nonorientable, evaluate, eval_k, attributes):
    """simplify() and simplify_hierarchy(): the options checked, the job run, its warnings."""
    if progress is not None and not callable(progress):
        raise ParameterError("progress: expected a callable or None")
    opts = _checked_options(caller, options)
    evaluate = bool(evaluate)
    eval_k = _check_range("eval_k", eval_k, 1, _specsimp.max_eval_k)
    split_nonmanifold = bool(split_nonmanifold)
    nonorientable = _nonorientable(nonorientable, split_nonmanifold)
    given = _arrays.attributes(attributes, V.shape[0])
    (Vc, Fc, P_parts, report, changes, old_to_new, Vin, Fin, carried, kept,
     levels) = _specsimp.simplify(V, F, opts, keep, progress, split_nonmanifold, nonorientable,
                                  evaluate, eval_k, given, level_vertices, level_ratios)
    if changes:
        warnings.warn(f"specsimp: mesh: {changes}", stacklevel=3)
    report = json.loads(report)
    if not report["reached_target"]:  # the CLI's exit status 3
        warnings.warn(f"specsimp: target not reached: {report['message']}", UserWarning,
                      stacklevel=3)
    return Vc, Fc, P_parts, report, Vin, Fin, old_to_new, carried, kept, levels


def simplify_hierarchy(V, F, levels, method="fast", k=None, threads=None, *, keep=None,
                       split_nonmanifold=False, nonorientable=None, eval_k=100, evaluate=True,
                       progress=None, attributes=None, **options):
    """Simplifies (V, F) to every count of `levels` in one run (a multigrid or multiscale
    hierarchy); returns a Hierarchy (.levels, each with .V, .F, .P, .P_step, .metrics).

    levels: vertex counts (ints, e.g. [20000, 5000, 1000]) or fractions of the prepared
    input's vertices (floats in (0, 1)), in any order; the levels come out finest first.
    The run is simplify()'s to the smallest count, stopping at each larger one on the
    way down to keep a snapshot (the baselines qem, lowpass and uniform instead run
    once per level from the level before). Every other argument is simplify()'s; with
    evaluate=True each level is evaluated against the input (Level.metrics); given
    attributes are carried to every level (Level.attributes), kept vertices (keep=) are
    in every level (Level.kept).
    """
    V, F = _arrays.mesh(V, F)
    for key in ("target", "ratio"):
        if key in options:
            raise TypeError(f"simplify_hierarchy() got an unexpected keyword argument {key!r} "
                            "(the levels are the targets)")
    try:
        values = list(levels)
    except TypeError:
        raise ParameterError(f"levels: expected a sequence of vertex counts or fractions, "
                             f"got {levels!r}") from None
    if not values:
        raise ParameterError("levels: no level given")
    counts, fractions = [], []
    for x in values:
        if isinstance(x, (int, np.integer)) and not isinstance(x, bool):
            counts.append(int(x))
        else:
            fractions.append(_check_range("levels", x, 0.0, 1.0, float, True, True))
    if counts and fractions:
        raise ParameterError("levels: give vertex counts or fractions, not both")
    keep = _keep_indices(keep, V.shape[0])
    (_, _, _, report, Vin, Fin, old_to_new, _, _, parts) = _run(
        "simplify_hierarchy", V, F, dict(options, target=None, ratio=None, method=method, k=k,
                                         threads=threads), keep, counts, fractions, progress,
        split_nonmanifold, nonorientable, evaluate, eval_k, attributes)
    described = report.get("hierarchy", [])
    out = []
    for i, (Vl, Fl, P, P_step, target, reached, carried, kept) in enumerate(parts):
        metrics = described[i].get("metrics") if i < len(described) else None
        out.append(Level(Vl, Fl, _csr(P), _csr(P_step), target, reached, metrics,
                         _arrays.attributes_dict(carried), kept))
    return Hierarchy(out, report, Vin, Fin, old_to_new)


def simplify_dataset(inputs, out_dir, target=None, ratio=None, method="fast", k=None,
                     threads=None, *, format=None, overwrite=False, attributes=True,
                     split_nonmanifold=False, nonorientable=None, eval_k=100, evaluate=True,
                     **options):
    """Simplifies many meshes into `out_dir`, as `specsimp simplify IN... --out DIR`:
    returns the content of DIR/summary.json as a dict ("meshes": one dict a mesh with its
    input, status ("ok", "target not reached", "failed"), message, seconds, warnings and,
    unless it failed, its mesh, P and report files, vertex counts and metrics; plus
    "wall_seconds", "ok", "missed", "failed", "summary_md", "summary_json").

    inputs: a path or a sequence of them, each a mesh file, a directory (its .obj .off
    .ply .stl files), a glob pattern ("scans/*.ply") or a list file ("@list.txt": one path
    a line, relative to the list, '#' comments). Each mesh NAME gets out_dir/NAME.EXT (the
    input's format, or `format`: "obj", "off", "ply"), NAME.mtx (P) and NAME.json (the
    report), written together or not at all; existing outputs are not replaced unless
    overwrite=True. A mesh that fails never stops the others (its one-line reason is in
    the summary). Large inputs (above 4 MB) run one at a time with every thread, the
    others one per thread (threads=None: all cores); the outputs do not depend on it.
    attributes=False drops per-vertex attributes; the other keywords are simplify()'s.
    Each mesh's warnings are also given as UserWarnings. Ctrl-C stops the run
    (KeyboardInterrupt): no mesh starts after it, the running ones leave nothing, the
    meshes done stay written, no summary is written.
    """
    if isinstance(inputs, (str, bytes, os.PathLike)):
        inputs = [inputs]
    try:
        paths = [_arrays.path(p) for p in inputs]
    except TypeError:
        raise ParameterError(f"inputs: expected a path or a sequence of paths, got {inputs!r}") \
            from None
    if (target is None) == (ratio is None):
        raise ParameterError("give target or ratio (one of them)")
    if format not in (None, "obj", "off", "ply"):
        raise ParameterError(f"format: expected obj, off, ply or None, got {format!r}")
    opts = _checked_options("simplify_dataset", dict(options, target=target, ratio=ratio,
                                                     method=method, k=k, threads=threads))
    eval_k = _check_range("eval_k", eval_k, 1, _specsimp.max_eval_k)
    split_nonmanifold = bool(split_nonmanifold)
    nonorientable = _nonorientable(nonorientable, split_nonmanifold)
    md, js, ok, missed, failed = _specsimp.simplify_dataset(
        paths, _arrays.path(out_dir), opts, split_nonmanifold, nonorientable,
        bool(evaluate), eval_k, format or "", bool(overwrite), bool(attributes))
    with open(js, encoding="utf-8") as f:
        summary = json.load(f)
    for mesh in summary["meshes"]:
        for line in mesh["warnings"]:
            warnings.warn(line, UserWarning, stacklevel=2)
    summary.update(ok=ok, missed=missed, failed=failed, summary_md=md, summary_json=js)
    return summary


def _options_doc(positional=_POSITIONAL, first=()):
    """The signature of simplify() (or simplify_hierarchy(): its `first` positional
    parameters, then `positional` of the table) and the documentation of its options,
    from the table."""
    import inspect
    P = inspect.Parameter
    params = [P(key, P.POSITIONAL_OR_KEYWORD) for key in ("V", "F") + first]
    params += [P(key, P.POSITIONAL_OR_KEYWORD,
                 default=_OPTION[key]["default"] if key in ("method",) else None)
               for key in positional]
    job = dict(keep=None, split_nonmanifold=False, nonorientable=None, eval_k=100,
               evaluate=True, progress=None, attributes=None)
    params += [P(key, P.KEYWORD_ONLY, default=value) for key, value in job.items()]
    params += [P(o["key"], P.KEYWORD_ONLY, default=o["default"])
               for o in OPTIONS if o["key"] not in _POSITIONAL]
    lines = ["", "    Options (CLI flag; default; range):"]
    for o in OPTIONS:
        if o["key"] in _POSITIONAL and o["key"] not in positional:
            continue  # simplify_hierarchy()'s levels are its targets
        default = "automatic" if o["default"] is None and o["automatic"] else repr(o["default"])
        if o["default"] is None and not o["automatic"]:
            default = "None"
        what = o["range"] or (", ".join(o["choices"]) if o["choices"] else "True/False")
        used = f" [{', '.join(o['methods'])}]" if o["methods"] else ""
        lines.append(f"    {o['key']} ({o['flag']}; {default}; {what}){used}: {o['help']}"
                     + (f" (automatic: {o['automatic_help']})" if o["automatic_help"] else ""))
    return inspect.Signature(params), "\n".join(lines) + "\n"


simplify.__signature__, _doc = _options_doc()
if simplify.__doc__:  # None under python -OO
    simplify.__doc__ += _doc
simplify_hierarchy.__signature__, _doc = _options_doc(("method", "k", "threads"), ("levels",))
if simplify_hierarchy.__doc__:
    simplify_hierarchy.__doc__ += _doc
del _doc


def laplacian(V, F, unit_area=True):
    """The cotangent Laplacian L (n x n, symmetric positive semi-definite: L_ii =
    sum_j w_ij, L_ij = -w_ij) and the barycentric mass matrix M (n x n diagonal), both
    scipy.sparse.csr_matrix, of the generalized eigenproblem L v = lambda M v.
    unit_area=True (as every function here): of the mesh scaled to surface area 1
    (M sums to 1; L does not depend on the scale), so that scipy's eigsh(L, M=M) gives
    eigs()'s eigenpairs; unit_area=False: of the mesh as given (M sums to its area)."""
    V, F = _arrays.mesh(V, F)
    L_parts, mass = _specsimp.laplacian(V, F, bool(unit_area))
    return _csr(L_parts), scipy.sparse.diags(mass, format="csr")


class Eigenpairs(tuple):
    """What eigs() returns: the pair (values, vectors), unpacked as `lam, phi = ...`, that
    also says at which scale it was computed: unit_area True for the mesh scaled to
    surface area 1, False for the mesh as given."""

    def __new__(cls, values, vectors, unit_area):
        self = super().__new__(cls, (values, vectors))
        self.unit_area = bool(unit_area)
        return self

    def __getnewargs__(self):
        return (self[0], self[1], self.unit_area)

    @property
    def values(self):
        return self[0]

    @property
    def vectors(self):
        return self[1]

    def __repr__(self):
        return (f"specsimp.Eigenpairs({len(self[0])} eigenpairs, "
                f"unit_area={self.unit_area})")


def eigs(V, F, k, unit_area=True):
    """The k smallest eigenpairs of L v = lambda M v as Eigenpairs (lam, phi): lam
    ascending (k,), phi n x k M-orthonormal (phi.T @ M @ phi = I), signs fixed (the
    largest-magnitude entry of each vector is positive). unit_area=True (as every function
    here, evaluate() included): of the mesh scaled to surface area 1; unit_area=False: of
    the mesh as given (lam times the area is the unit-area lam). Raises ParameterError
    unless 1 <= k < n."""
    V, F = _arrays.mesh(V, F)
    k = _check_range("k", k, 1, max(1, V.shape[0] - 1))
    lam, phi = _specsimp.eigs(V, F, k, bool(unit_area))
    return Eigenpairs(lam, phi, unit_area)


def _scale_name(unit_area):
    return "the unit-area mesh" if unit_area else "the mesh at its own scale (unit_area=False)"


def _checked_eigenpairs(V, F, eig, unit_area):
    """eig as float64 (lam, phi) once it is shown to be eigenpairs of (V, F) at the scale
    unit_area asks for: of that scale when it says so (Eigenpairs), phi n x k and
    M-orthonormal for that scale's M, lam its Rayleigh quotients (a lam or phi of the
    other scale is off by the area). Raises ParameterError."""
    if isinstance(eig, Eigenpairs) and eig.unit_area != bool(unit_area):
        raise ParameterError(
            f"eig: eigenpairs of {_scale_name(eig.unit_area)}, but unit_area={bool(unit_area)}"
            f" asks for {_scale_name(unit_area)}: compute them with "
            f"eigs(V, F, k, unit_area={bool(unit_area)})")
    try:
        lam, phi = eig
    except (TypeError, ValueError):
        raise ParameterError("eig: expected a pair (lam, phi), as eigs() returns") from None
    lam = np.asarray(lam, dtype=np.float64)
    phi = np.asarray(phi, dtype=np.float64)
    if lam.ndim != 1 or phi.ndim != 2 or phi.shape != (V.shape[0], lam.shape[0]):
        raise ParameterError(f"eig: expected lam (k,) and phi ({V.shape[0]}, k), got shapes "
                             f"{lam.shape} and {phi.shape}")
    if not (np.isfinite(lam).all() and np.isfinite(phi).all()):
        raise ParameterError("eig: an entry is not finite")
    L, M = laplacian(V, F, unit_area=unit_area)
    norms = M.diagonal() @ (phi ** 2)
    worst = int(np.argmax(np.abs(norms - 1)))
    if abs(norms[worst] - 1) > 1e-6:
        raise ParameterError(
            f"eig: phi is not M-orthonormal on {_scale_name(unit_area)} (vector {worst} has "
            f"M-norm^2 {norms[worst]:.6g}, not 1): eigenpairs of another scale or mesh? "
            f"Compute them with eigs(V, F, k, unit_area={bool(unit_area)})")
    rayleigh = np.einsum("ij,ij->j", phi, L @ phi)
    tol = 1e-6 * max(1.0, float(np.abs(lam).max()))
    worst = int(np.argmax(np.abs(rayleigh - lam)))
    if abs(rayleigh[worst] - lam[worst]) > tol:
        raise ParameterError(
            f"eig: lam[{worst}] = {lam[worst]:.6g} is not the eigenvalue of phi[:, {worst}] on "
            f"{_scale_name(unit_area)} ({rayleigh[worst]:.6g}): lam and phi of different "
            f"scales or meshes?")
    return lam, phi


def evaluate(V, F, Vc, Fc, P=None, k=100, k_levd=15):
    """Spectral quality of a coarse mesh (Vc, Fc) against the fine (V, F), as
    `specsimp eval --json`, on both meshes scaled to surface area 1 (the metrics are
    defined at that scale; eigs() and heat_kernel_signature() use it too): a dict with
    CL and CD (||C||_L, ||C||_D over k_eval eigenvectors), levd, eig_rel_err_first, eig_rel_err_all, cut_gap (the relative gap
    between the fine eigenvalues k_eval and k_eval + 1; below 0.25 / k_eval the cut splits
    a near-repeated pair and CL, CD hinge on it), hks_diag_err (a list of {"t", "err"}
    for t = 0.001, 0.01, 0.1: the relative error ||h~ - P h||_M~ / ||P h||_M~ of the
    diagonal heat kernel signature h(x) = sum_i exp(-lambda_i t) phi_i(x)^2 over the
    first k_eval eigenpairs of each mesh, M~ the coarse mass; heat_kernel_signature()
    with reference None is that h), both spectra (unit area,
    zero round-off removed) and the counts, plus "C", the k_eval x k_eval functional map
    (numpy; rows: coarse basis, columns: fine basis). P: the coarse x fine projection
    (sparse or dense; None: the closest-point projection, as the CLI without --P); a P
    that carries the fine vertices far from the coarse ones (the P of another mesh) raises
    InputError. "fine" and "coarse" are None, "P" is "given" or "closest-point". Ctrl-C
    raises KeyboardInterrupt at the eigensolver's next step."""
    V, F = _arrays.mesh(V, F)
    Vc, Fc = _arrays.mesh(Vc, Fc, "coarse ")
    k = _check_range("k", k, 1, _specsimp.max_eval_k)
    k_levd = _check_range("k_levd", k_levd, 1, _specsimp.max_eval_k)
    parts = None if P is None else _csr_parts(P, Vc.shape[0], V.shape[0])
    text, C = _specsimp.evaluate(V, F, Vc, Fc, parts, k, k_levd)
    out = json.loads(text)
    out["fine"] = out["coarse"] = None
    out["C"] = C
    return out


def functional_map(V, F, Vc, Fc, P=None, k=100):
    """The k x k functional map C = Phi~^T M~ P Phi between the fine and the coarse mesh
    (unit area, Eq. 4.1 of the thesis): evaluate(...)["C"]."""
    return evaluate(V, F, Vc, Fc, P, k)["C"]


def heat_kernel_signature(V, F, t, k=100, reference=None, unit_area=True, eig=None):
    """Heat kernel signature over the first k eigenpairs (of the unit-area mesh when
    unit_area, as `specsimp compare` draws it).

    reference None: the classic HKS(x, t) = sum_i exp(-lambda_i t) phi_i(x)^2, one value
    per vertex; t may be a sequence of times (then an n x len(t) array).
    reference a vertex index: the library's heat_kernel_signature, k_t(reference, x) =
    sum_i exp(-lambda_i t) phi_i(reference) phi_i(x) (thesis §4.2.6), t a number.
    eig: precomputed eigenpairs of (V, F), eigs(V, F, k, unit_area=unit_area), to use
    instead of computing k of them; they must be of the scale unit_area asks for
    (checked: ParameterError otherwise, as the HKS of another scale is a different
    function)."""
    V, F = _arrays.mesh(V, F)
    if eig is None:
        lam, phi = eigs(V, F, min(k, V.shape[0] - 1), unit_area=unit_area)
    else:
        lam, phi = _checked_eigenpairs(V, F, eig, unit_area)
    times = np.atleast_1d(np.asarray(t, dtype=np.float64))
    if times.ndim != 1 or not np.isfinite(times).all() or (times < 0).any():
        raise ParameterError(f"t: expected finite times >= 0, got {t!r}")
    if reference is not None:
        if times.size != 1:
            raise ParameterError("t: one time with a reference vertex")
        ref = _check_range("reference", reference, 0, V.shape[0] - 1)
        return _specsimp.hks_reference(lam, np.asfortranarray(phi), ref, float(times[0]))
    h = (phi ** 2) @ np.exp(-np.outer(lam, times))
    return h[:, 0] if np.ndim(t) == 0 else h
