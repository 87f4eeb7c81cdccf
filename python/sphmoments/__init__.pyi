"""Type stubs of sphmoments (the native functions live in sphmoments._sphmoments)."""

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Union

import numpy as np
import numpy.typing as npt

__version__: str
KERNELS: list[str]
SURFACE_METHODS: list[str]
ARRANGEMENTS: list[str]
CLASSIFY_DEFAULTS: dict[str, float]
VOLUME_NAMES: list[str]
MASS_NAMES: list[str]
DENSITY_NAMES: list[str]

ArrayLike = npt.ArrayLike
PathLike = Union[str, os.PathLike[str]]
Table = Mapping[str, ArrayLike]
Boundary = Union[
    Mapping[str, ArrayLike],
    tuple[ArrayLike, ArrayLike],
    tuple[ArrayLike, ArrayLike, ArrayLike],
]

def moments(
    positions: Union[ArrayLike, Table],
    volumes: Union[float, ArrayLike, None] = None,
    h: Union[float, ArrayLike, str, None] = None,
    *,
    dim: int | None = None,
    kernel: str = "wendland-c2",
    cheap: bool = False,
    boundary: Boundary | None = None,
    boundary_where: str | None = None,
    smoothing_length: Union[float, ArrayLike, str, None] = None,
    support_factor: float | None = None,
    volume_from: str | None = None,
    mass_from: str | None = None,
    density_from: str | None = None,
    periodic: Union[str, Sequence[str], None] = None,
    domain: Sequence[tuple[float, float]] | None = None,
    force: bool = False,
    threads: int | None = None,
) -> dict[str, np.ndarray]: ...
def classify(
    positions: Union[ArrayLike, Table],
    volumes: Union[float, ArrayLike, None] = None,
    h: Union[float, ArrayLike, str, None] = None,
    *,
    dim: int | None = None,
    kernel: str = "wendland-c2",
    boundary: Boundary | None = None,
    boundary_where: str | None = None,
    smoothing_length: Union[float, ArrayLike, str, None] = None,
    support_factor: float | None = None,
    volume_from: str | None = None,
    mass_from: str | None = None,
    density_from: str | None = None,
    periodic: Union[str, Sequence[str], None] = None,
    domain: Sequence[tuple[float, float]] | None = None,
    force: bool = False,
    threads: int | None = None,
    surface_method: str = "paper",
    surface_drop: float | None = None,
    lambda_candidate: float | None = None,
    lambda_isolated: float | None = None,
    resolution_drop: float | None = None,
    coarsen_margin: float | None = None,
) -> dict[str, np.ndarray]: ...
def kernels(dim: int = 2) -> dict[str, Union[list[str], np.ndarray]]: ...
def generate(
    arrangement: str,
    dim: int,
    dx: float,
    extent: Sequence[float],
    *,
    seed: int = 1,
    jitter: float = 0.25,
    min_dist: float | None = None,
    two_resolution: float | None = None,
    free_surface: Sequence[str] = (),
    perturb_region: Sequence[float] | None = None,
    remove_fraction: float = 0.0,
    add_fraction: float | None = None,
    add_min_dist: float | None = None,
) -> dict[str, np.ndarray]: ...
def read(path: PathLike) -> dict[str, np.ndarray]: ...
def write(path: PathLike, columns: Mapping[str, ArrayLike]) -> list[str]: ...

@dataclass(frozen=True)
class PySPHArray:
    name: str
    columns: dict[str, np.ndarray]
    constants: dict[str, np.ndarray]
    h: np.ndarray
    def __len__(self) -> int: ...
    def positions(self, dim: int) -> np.ndarray: ...
    @property
    def volumes(self) -> np.ndarray: ...
    def as_boundary(self, dim: int) -> dict[str, np.ndarray]: ...

@dataclass(frozen=True)
class PySPHOutput:
    arrays: dict[str, PySPHArray]
    solver_data: dict[str, object]
    kernel: str | None
    radius_scale: float
    sphmoments_kernel: str | None = None
    def __getitem__(self, name: str) -> PySPHArray: ...
    @property
    def time(self) -> float: ...

def read_pysph(
    path: PathLike,
    *,
    kernel: object | None = None,
    radius_scale: float | None = None,
    use_pysph: bool | None = None,
) -> PySPHOutput: ...
