"""sphmoments: SPH interpolation moments matrix diagnostics and the adaptivity criterion.

The functions call the sphmoments library (Rust) that the ``sphmoments`` command line calls,
so their results equal the command line's output bit for bit.

Conventions (see docs/python.md):

* ``h`` is the kernel **support radius** (W = 0 for r >= h); a code whose support is F times
  its smoothing length h_s passes ``smoothing_length=h_s, support_factor=F``.
* All quantities are in one consistent unit system: positions and h in a length unit L,
  volumes V = m/rho in L^d; the moments matrix is dimensionless.
* Results are dicts of NumPy arrays named like the command line's CSV columns.
"""

from __future__ import annotations

import os

import numpy as np

from . import _sphmoments
from ._sphmoments import (
    ARRANGEMENTS,
    CLASSIFY_DEFAULTS,
    DENSITY_NAMES,
    KERNELS,
    MASS_NAMES,
    SURFACE_METHODS,
    VOLUME_NAMES,
    __version__,
    classify,
    generate,
    kernels,
    moments,
)
from ._pysph import PySPHArray, PySPHOutput, read_pysph

__all__ = [
    "ARRANGEMENTS",
    "CLASSIFY_DEFAULTS",
    "DENSITY_NAMES",
    "KERNELS",
    "MASS_NAMES",
    "PySPHArray",
    "PySPHOutput",
    "SURFACE_METHODS",
    "VOLUME_NAMES",
    "__version__",
    "classify",
    "generate",
    "kernels",
    "moments",
    "read",
    "read_pysph",
    "write",
]


def read(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Read the columns of a particle file, chosen by extension.

    Parameters
    ----------
    path : str or os.PathLike
        A ``.csv``, ``.vtu``, ``.vtp``, legacy ``.vtk`` or ``.npz`` file.

    Returns
    -------
    dict of numpy.ndarray
        ``.csv``: one array per header field: int64 when every cell is an integer literal
        (``12``, ``-3``), float64 when every cell is a number, else str.
        ``.vtu``/``.vtp``/``.vtk``: the points as ``x, y, z``, then every point-data array
        (``NAME_0, NAME_1, ...`` for several components) as float64; a file whose arrays hold
        ``x`` and ``y`` already (sphmoments' own ``.vtu`` output) gets no separate point
        columns. ``.npz``: every array, as ``numpy.load`` gives it. Values are in the file's
        own units; the dict can be given to ``moments`` and ``classify`` as a table.

    Raises
    ------
    ValueError
        A malformed file or an unknown extension.
    FileNotFoundError
        A missing file.
    """
    if os.fspath(path).lower().endswith(".npz"):
        if not os.path.exists(path):
            raise FileNotFoundError(f"{os.fspath(path)}: No such file or directory")
        with np.load(path) as archive:
            return {name: archive[name] for name in archive.files}
    return _sphmoments.read(os.fspath(path))


def write(path: str | os.PathLike[str], columns: dict[str, object]) -> list[str]:
    """Write columns to ``.csv``, ``.vtu`` (ParaView) or ``.npz`` by the extension, atomically.

    Parameters
    ----------
    path : str or os.PathLike
        The file; its extension chooses the format.
    columns : mapping of str to array_like
        1-D arrays of equal length: integer and bool dtypes are written as unsigned 32-bit
        counts, or, when a value is negative or above 2^32 - 1, as float64 (exact: CSV shows
        ``-3``; values beyond 2^53 in magnitude are refused); floats as float64 in shortest
        round-trip form, strings as text. The
        ``matrix`` entry of a ``moments``/``classify`` result is left out (the ``m{i}{j}``
        columns hold its entries). The points of a ``.vtu`` are the ``x, y[, z]`` columns,
        in the length unit of the data.

    Returns
    -------
    list of str
        The text columns left out of ``.vtu``/``.npz`` because they are not numbers.

    Raises
    ------
    ValueError
        Columns of different lengths, an integer beyond 2^53 in magnitude that is no
        unsigned 32-bit count, an unknown extension.
    """
    return _sphmoments.write(os.fspath(path), dict(columns))
