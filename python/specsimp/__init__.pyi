# SPDX-License-Identifier: GPL-3.0-or-later
# Type stubs of the specsimp package (docstrings: python/specsimp/__init__.py).
from os import PathLike
from typing import Any, Callable, Dict, List, Literal, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt
import scipy.sparse

from ._errors import Cancelled as Cancelled
from ._errors import Error as Error
from ._errors import InputError as InputError
from ._errors import NumericalError as NumericalError
from ._errors import ParameterError as ParameterError

_Path = Union[str, PathLike[str]]
_Array = npt.ArrayLike
_F64 = npt.NDArray[np.float64]
_I32 = npt.NDArray[np.int32]

METHODS: Tuple[str, ...]

def version() -> str: ...
_Attributes = Dict[str, npt.NDArray[Any]]

@overload
def read_mesh(path: _Path, attributes: Literal[False] = ...) -> Tuple[_F64, _I32]: ...
@overload
def read_mesh(path: _Path, attributes: Literal[True]) -> Tuple[_F64, _I32, _Attributes]: ...
def write_mesh(path: _Path, V: _Array, F: _Array,
               attributes: Optional[Dict[str, _Array]] = ...) -> None: ...
NONORIENTABLE: Tuple[str, ...]

def repair(V: _Array, F: _Array, split_nonmanifold: bool = ...,
           nonorientable: Optional[str] = ...) -> Tuple[_F64, _I32, dict]: ...
def write_matrix_market(path: _Path, P: Any) -> None: ...
def read_matrix_market(path: _Path) -> scipy.sparse.csr_matrix: ...

class Result:
    V: _F64
    F: _I32
    P: scipy.sparse.csr_matrix
    report: dict
    input_V: _F64
    input_F: _I32
    old_to_new: _I32
    attributes: _Attributes
    kept: _I32

OPTIONS: Tuple[Dict[str, Any], ...]

def simplify(
    V: _Array,
    F: _Array,
    target: Optional[int] = ...,
    ratio: Optional[float] = ...,
    method: str = ...,
    k: Optional[int] = ...,
    threads: Optional[int] = ...,
    *,
    keep: Optional[_Array] = ...,
    partitions: Optional[int] = ...,
    vertices_per_partition: Optional[int] = ...,
    similar: int = ...,
    candidates: int = ...,
    cost: str = ...,
    placements: Sequence[float] = ...,
    refresh_fraction: float = ...,
    local_correction: bool = ...,
    screening: bool = ...,
    placement_margin: float = ...,
    global_stage: float = ...,
    global_k: Optional[int] = ...,
    final_stage: float = ...,
    one_partition_vertices: int = ...,
    cost_head: Optional[int] = ...,
    geometric_weight: Optional[float] = ...,
    step_weight: Optional[float] = ...,
    scale_invariant: bool = ...,
    part_optimum: bool = ...,
    key_seed: int = ...,
    rescore_every: int = ...,
    max_dihedral: float = ...,
    surface_check: bool = ...,
    polish: Optional[int] = ...,
    polish_k: int = ...,
    polish_move: float = ...,
    split_nonmanifold: bool = ...,
    nonorientable: Optional[str] = ...,
    eval_k: int = ...,
    evaluate: bool = ...,
    progress: Optional[Callable[[str, float], Optional[bool]]] = ...,
    attributes: Optional[Dict[str, _Array]] = ...,
) -> Result: ...
class Level:
    V: _F64
    F: _I32
    P: scipy.sparse.csr_matrix
    P_step: scipy.sparse.csr_matrix
    target: int
    reached_target: bool
    metrics: Optional[dict]
    attributes: _Attributes
    kept: _I32

class Hierarchy:
    levels: List[Level]
    report: dict
    input_V: _F64
    input_F: _I32
    old_to_new: _I32
    def __len__(self) -> int: ...
    def __getitem__(self, i: int) -> Level: ...
    def prolongation(self, i: int) -> scipy.sparse.csr_matrix: ...

def prolongation(Vc: _Array, Fc: _Array, V: _Array, F: _Array) -> scipy.sparse.csr_matrix: ...

def simplify_hierarchy(
    V: _Array,
    F: _Array,
    levels: Sequence[Union[int, float]],
    method: str = ...,
    k: Optional[int] = ...,
    threads: Optional[int] = ...,
    *,
    keep: Optional[_Array] = ...,
    partitions: Optional[int] = ...,
    vertices_per_partition: Optional[int] = ...,
    similar: int = ...,
    candidates: int = ...,
    cost: str = ...,
    placements: Sequence[float] = ...,
    refresh_fraction: float = ...,
    local_correction: bool = ...,
    screening: bool = ...,
    placement_margin: float = ...,
    global_stage: float = ...,
    global_k: Optional[int] = ...,
    final_stage: float = ...,
    one_partition_vertices: int = ...,
    cost_head: Optional[int] = ...,
    geometric_weight: Optional[float] = ...,
    step_weight: Optional[float] = ...,
    scale_invariant: bool = ...,
    part_optimum: bool = ...,
    key_seed: int = ...,
    rescore_every: int = ...,
    max_dihedral: float = ...,
    surface_check: bool = ...,
    polish: Optional[int] = ...,
    polish_k: int = ...,
    polish_move: float = ...,
    split_nonmanifold: bool = ...,
    nonorientable: Optional[str] = ...,
    eval_k: int = ...,
    evaluate: bool = ...,
    progress: Optional[Callable[[str, float], Optional[bool]]] = ...,
    attributes: Optional[Dict[str, _Array]] = ...,
) -> Hierarchy: ...
def simplify_dataset(
    inputs: Union[_Path, Sequence[_Path]],
    out_dir: _Path,
    target: Optional[int] = ...,
    ratio: Optional[float] = ...,
    method: str = ...,
    k: Optional[int] = ...,
    threads: Optional[int] = ...,
    *,
    format: Optional[str] = ...,
    overwrite: bool = ...,
    attributes: bool = ...,
    split_nonmanifold: bool = ...,
    nonorientable: Optional[str] = ...,
    eval_k: int = ...,
    evaluate: bool = ...,
    **options: Any,
) -> Dict[str, Any]: ...
def laplacian(V: _Array, F: _Array, unit_area: bool = ...
              ) -> Tuple[scipy.sparse.csr_matrix, scipy.sparse.csr_matrix]: ...

class Eigenpairs(Tuple[_F64, _F64]):
    unit_area: bool
    def __new__(cls, values: _Array, vectors: _Array, unit_area: bool) -> Eigenpairs: ...
    @property
    def values(self) -> _F64: ...
    @property
    def vectors(self) -> _F64: ...

def eigs(V: _Array, F: _Array, k: int, unit_area: bool = ...) -> Eigenpairs: ...
# evaluate(): the dict of `specsimp eval --json` plus "C"; among its keys "hks_diag_err",
# List[Dict[str, float]] of {"t": time, "err": the diagonal HKS's relative error}.
def evaluate(V: _Array, F: _Array, Vc: _Array, Fc: _Array, P: Any = ..., k: int = ...,
             k_levd: int = ...) -> dict: ...
def functional_map(V: _Array, F: _Array, Vc: _Array, Fc: _Array, P: Any = ...,
                   k: int = ...) -> _F64: ...
def heat_kernel_signature(V: _Array, F: _Array, t: Union[float, Sequence[float]], k: int = ...,
                          reference: Optional[int] = ..., unit_area: bool = ...,
                          eig: Optional[Tuple[_Array, _Array]] = ...) -> _F64: ...
