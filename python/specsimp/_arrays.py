# SPDX-License-Identifier: GPL-3.0-or-later
"""Checks of the arrays and file names handed to specsimp. Each array check returns a
numpy array (the given one when it already is one: nothing is copied here, except that
extended-precision floats become float64 before they are checked) or raises InputError;
the compiled part then converts it once, straight into the library's matrices."""

import os

import numpy as np

from ._errors import InputError

_NUMERIC_KINDS = "iuf"  # signed, unsigned, floating point


def path(p):
    """A file name (str, bytes or os.PathLike) as the bytes the operating system gets:
    os.fsencode, so a str from os.fsdecode (undecodable bytes as surrogates) names the file
    it came from. Raises InputError for a name that no file can have (an embedded NUL, a
    str that cannot be encoded)."""
    try:
        raw = os.fsencode(p)
    except TypeError:
        raise InputError(f"expected a file name (str, bytes or os.PathLike), got "
                         f"{type(p).__name__}") from None
    except UnicodeEncodeError as e:
        raise InputError(f"file name {p!r} cannot be encoded for the file system ({e.reason} "
                         f"at position {e.start})") from None
    if b"\0" in raw:
        raise InputError(f"file name {p!r} contains a NUL character")
    return raw


def _as_array(a, name):
    try:
        arr = np.asarray(a)
    except (ValueError, TypeError) as e:  # ragged nested lists and the like
        raise InputError(f"{name}: not an array ({e})") from None
    if arr.dtype.kind not in _NUMERIC_KINDS:
        raise InputError(f"{name}: expected a real numeric array, got dtype {arr.dtype}")
    if arr.dtype.kind == "f" and arr.dtype.itemsize > 8:
        # Checked as the library gets it: a long double beyond float64's range is inf there.
        with np.errstate(over="ignore"):
            arr = arr.astype(np.float64)
    return arr


def _as_rows3(a, name, what):
    arr = _as_array(a, name)
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise InputError(f"{name}: expected an n x 3 array of {what}, got shape {arr.shape}")
    if arr.shape[0] == 0:
        raise InputError(f"{name}: no {what}")
    return arr


def vertices(V, name="V"):
    """V as an n x 3 real array with finite values, n >= 1."""
    arr = _as_rows3(V, name, "vertex positions")
    if arr.dtype.kind == "f" and not np.isfinite(arr).all():
        bad = int(np.argwhere(~np.isfinite(arr))[0][0])
        raise InputError(f"{name}: vertex {bad} has a coordinate that is not finite")
    return arr


def faces(F, num_vertices, name="F"):
    """F as an m x 3 integer-valued array with indices in [0, num_vertices), m >= 1."""
    arr = _as_rows3(F, name, "faces")
    if arr.dtype.kind == "f":
        if not np.isfinite(arr).all() or not (arr == np.round(arr)).all():
            raise InputError(f"{name}: face indices must be integers")
    lo, hi = arr.min(), arr.max()
    if lo < 0:
        raise InputError(f"{name}: negative vertex index {lo}")
    if hi >= num_vertices:
        raise InputError(f"{name}: vertex index {hi} out of range (the mesh has "
                         f"{num_vertices} vertices)")
    return arr


def mesh(V, F, prefix=""):
    """(V, F) checked together."""
    Varr = vertices(V, prefix + "V")
    return Varr, faces(F, Varr.shape[0], prefix + "F")


# Per-vertex attributes: numpy dtype <-> the library's storage type (PLY type names).
_PLY_TYPES = {"int8": "char", "uint8": "uchar", "int16": "short", "uint16": "ushort",
              "int32": "int", "uint32": "uint", "float32": "float", "float64": "double"}
_DTYPES = {ply: np.dtype(name) for name, ply in _PLY_TYPES.items()}
_KINDS = ("color", "normal", "texcoord")  # the names that give their kind; others: scalar


def _storage_type(arr, name):
    """The PLY type an attribute array is stored as: its own dtype where PLY has it; bool as
    uchar, 64-bit integers as int or uint (when every value fits), float16 as float."""
    kind, size = arr.dtype.kind, arr.dtype.itemsize
    if arr.dtype.name in _PLY_TYPES:
        return _PLY_TYPES[arr.dtype.name]
    if kind == "b":
        return "uchar"
    if kind in "iu":
        target = np.dtype(np.int32 if kind == "i" else np.uint32)
        info = np.iinfo(target)
        if arr.size and (arr.min() < info.min or arr.max() > info.max):
            raise InputError(f"attributes[{name!r}]: values beyond {target.name}, the widest "
                             f"integer type a PLY file holds")
        return _PLY_TYPES[target.name]
    return "float" if kind == "f" and size < 4 else "double"


def attributes(given, num_vertices):
    """A dict name -> array (n,) or (n, c), as the list the compiled part takes: (name,
    kind, PLY type, n x c float64 values) per attribute. Its kind follows its name
    ("color", "normal", "texcoord"; any other name a scalar), its type its dtype."""
    if given is None:
        return []
    if not isinstance(given, dict):
        raise InputError(f"attributes: expected a dict name -> array, got {type(given).__name__}")
    out = []
    for name, values in given.items():
        if not isinstance(name, str) or not name:
            raise InputError(f"attributes: expected non-empty str names, got {name!r}")
        if isinstance(values, np.ndarray) and values.dtype.kind == "b":
            values = values.astype(np.uint8)
        arr = _as_array(values, f"attributes[{name!r}]")
        if arr.ndim == 1:
            arr = arr[:, None]
        if arr.ndim != 2 or arr.shape[0] != num_vertices or arr.shape[1] == 0:
            raise InputError(f"attributes[{name!r}]: expected shape ({num_vertices},) or "
                             f"({num_vertices}, c), got {np.shape(values)}")
        if arr.dtype.kind == "f" and not np.isfinite(arr).all():
            raise InputError(f"attributes[{name!r}]: a value is not finite")
        kind = name if name in _KINDS else "scalar"
        out.append((name, kind, _storage_type(arr, name), arr.astype(np.float64)))
    return out


def attributes_dict(items):
    """The compiled part's list of attributes as a dict name -> array of the storage dtype:
    (n,) for a scalar of one column, else (n, c)."""
    out = {}
    for name, kind, ply_type, values in items:
        arr = np.ascontiguousarray(values.astype(_DTYPES[ply_type]))
        out[name] = arr[:, 0] if kind == "scalar" and arr.shape[1] == 1 else arr
    return out
