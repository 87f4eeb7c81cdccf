"""Reading PySPH's output files (``pysph.solver.utils.dump``: ``.npz`` and ``.hdf5``)."""

from __future__ import annotations

import io
import json
import math
import os
import pickle
import re
import zipfile
from dataclasses import dataclass, field

import numpy as np

# PySPH's kernels (pysph/base/kernels.py, 1.0b2): support = radius_scale * h, and the sphmoments
# kernel of the same shape (docs/conventions.md § 2; None: no sphmoments kernel has it).
PYSPH_KERNELS: dict[str, tuple[float, str | None]] = {
    "CubicSpline": (2.0, "cubic-spline"),
    "WendlandQuintic": (2.0, "wendland-c2"),
    "WendlandQuinticC2_1D": (2.0, None),
    "WendlandQuinticC4": (2.0, "wendland-c4"),
    "WendlandQuinticC4_1D": (2.0, None),
    "WendlandQuinticC6": (2.0, "wendland-c6"),
    "WendlandQuinticC6_1D": (2.0, None),
    "QuinticSpline": (3.0, "quintic-spline"),
    "Gaussian": (3.0, "gaussian"),
    "SuperGaussian": (3.0, None),
}


@dataclass(frozen=True)
class PySPHArray:
    """One particle array of a PySPH output file (``fluid``, ``boundary``, ``solid``, ...).

    Attributes
    ----------
    name : str
        The array's name in the file.
    columns : dict of str to numpy.ndarray
        Every property the file stores, by name in alphabetical order, with PySPH's dtypes
        (``x, y, z, u, v, w, m, rho, p, h, ...``): 1-D of length N, or (N, stride) for a
        property with a stride. ``columns["h"]`` is PySPH's smoothing length, as stored.
    constants : dict of str to numpy.ndarray
        The array's constants.
    h : numpy.ndarray
        The support radius of each particle in this project's convention (W = 0 for r >= h):
        ``radius_scale * columns["h"]``, float64, shape (N,).
    """

    name: str
    columns: dict[str, np.ndarray]
    constants: dict[str, np.ndarray]
    h: np.ndarray

    def __len__(self) -> int:
        return len(self.h)

    def positions(self, dim: int) -> np.ndarray:
        """The (N, dim) positions: the columns x, y (dim 2) or x, y, z (dim 3)."""
        if dim not in (2, 3):
            raise ValueError(f"dim must be 2 or 3, got {dim}")
        return np.column_stack([self.columns[a] for a in "xyz"[:dim]]).astype(np.float64)

    @property
    def volumes(self) -> np.ndarray:
        """V = m / rho of each particle (float64)."""
        return np.asarray(self.columns["m"], np.float64) / np.asarray(
            self.columns["rho"], np.float64
        )

    def as_boundary(self, dim: int) -> dict[str, np.ndarray]:
        """The array as ``moments``/``classify``'s ``boundary`` argument: positions, volumes
        and support radii."""
        return {"positions": self.positions(dim), "volumes": self.volumes, "h": self.h}


@dataclass(frozen=True)
class PySPHOutput:
    """What ``read_pysph`` returns: the particle arrays of one PySPH output file.

    Attributes
    ----------
    arrays : dict of str to PySPHArray
        The particle arrays by name (``out["fluid"]`` is ``out.arrays["fluid"]``).
    solver_data : dict
        PySPH's solver data: ``t`` (time), ``dt``, ``count`` (the iteration).
    kernel : str or None
        The PySPH kernel's class name, when given or recorded, else None.
    radius_scale : float
        The kernel's support in smoothing lengths (2 or 3); ``h = radius_scale * h_pysph``.
    sphmoments_kernel : str or None
        The sphmoments kernel of the same shape (``wendland-c2`` for ``WendlandQuintic``, ...),
        to pass as ``kernel=``; None when unknown or when no sphmoments kernel matches.
    """

    arrays: dict[str, PySPHArray]
    solver_data: dict[str, object]
    kernel: str | None
    radius_scale: float
    sphmoments_kernel: str | None = field(default=None)

    def __getitem__(self, name: str) -> PySPHArray:
        try:
            return self.arrays[name]
        except KeyError:
            raise KeyError(f"no particle array {name!r}; the file has {sorted(self.arrays)}")

    @property
    def time(self) -> float:
        """The solver time ``t`` of the output."""
        return float(self.solver_data["t"])


# --- the kernel ------------------------------------------------------------------------------


def _recorded_kernel(path: str) -> tuple[str | None, str]:
    """The kernel named by ``--kernel`` in the run's ``<fname>.info`` beside the file, and a
    description of where it was looked for."""
    directory, base = os.path.split(path)
    stem = re.sub(r"(_\d+)?\.(npz|hdf5)$", "", base, flags=re.IGNORECASE)
    stem = re.sub(r"_\d+$", "", stem)  # <fname>_<rank>_<count> of parallel runs
    info = os.path.join(directory, stem + ".info")
    if not os.path.isfile(info):
        return None, f"no {info}"
    try:
        with open(info, encoding="utf-8") as f:
            args = json.load(f).get("args", [])
    except (OSError, ValueError, AttributeError) as e:
        return None, f"{info} is not readable JSON ({e})"
    if not isinstance(args, list):
        return None, f"{info} has no argument list"
    for k, a in enumerate(args):
        if a == "--kernel" and k + 1 < len(args):
            return str(args[k + 1]), info
        if isinstance(a, str) and a.startswith("--kernel="):
            return a.split("=", 1)[1], info
    return None, f"{info} has no --kernel (the example's own default kernel is not recorded)"


def _kernel_scale(kernel: object) -> tuple[str, float]:
    """The class name and radius_scale of a PySPH kernel name or object."""
    if not isinstance(kernel, str):
        scale = getattr(kernel, "radius_scale", None)
        if scale is None:
            raise ValueError(
                f"kernel must be a PySPH kernel name or object, got {type(kernel).__name__}"
            )
        return type(kernel).__name__, float(scale)
    if kernel in PYSPH_KERNELS:
        return kernel, PYSPH_KERNELS[kernel][0]
    try:
        from pysph.base import kernels as pysph_kernels
    except ImportError:
        pysph_kernels = None
    cls = getattr(pysph_kernels, kernel, None) if pysph_kernels is not None else None
    if isinstance(cls, type) and hasattr(cls(), "radius_scale"):
        return kernel, float(cls().radius_scale)
    raise ValueError(
        f"unknown PySPH kernel {kernel!r}; known: {', '.join(PYSPH_KERNELS)}; "
        "or give radius_scale= (the support in smoothing lengths)"
    )


def _resolve_kernel(
    path: str, kernel: object | None, radius_scale: float | None
) -> tuple[str | None, float]:
    if radius_scale is not None:
        scale = float(radius_scale)
        if not (math.isfinite(scale) and scale > 0):
            raise ValueError(f"radius_scale must be a positive number, got {radius_scale}")
        if kernel is None:
            return None, scale
        try:
            name, known = _kernel_scale(kernel)
        except ValueError:
            return str(getattr(type(kernel), "__name__", kernel)) if not isinstance(
                kernel, str) else kernel, scale
        if known != scale:
            raise ValueError(
                f"radius_scale={scale} contradicts kernel {name} (radius_scale {known})"
            )
        return name, scale
    if kernel is None:
        kernel, where = _recorded_kernel(path)
        if kernel is None:
            raise ValueError(
                f"{path}: PySPH's output does not record the kernel ({where}); pass kernel= "
                "(the PySPH kernel's name, e.g. 'WendlandQuintic') or radius_scale= (its "
                "support in smoothing lengths)"
            )
    return _kernel_scale(kernel)


# --- reading without PySPH -------------------------------------------------------------------


class _ArrayUnpickler(pickle.Unpickler):
    """Unpickles the dicts of NumPy arrays PySPH's .npz holds, refusing every other global
    (``numpy.load(allow_pickle=True)`` would run whatever the file names)."""

    _ALLOWED = {
        ("numpy", "ndarray"): np.ndarray,
        ("numpy", "dtype"): np.dtype,
    }

    def find_class(self, module: str, name: str):
        if (module, name) in self._ALLOWED:
            return self._ALLOWED[(module, name)]
        if module in ("numpy.core.multiarray", "numpy._core.multiarray") and name in (
            "_reconstruct",
            "scalar",
        ):
            multiarray = getattr(np, "_core", None) or np.core
            return getattr(multiarray.multiarray, name)
        raise pickle.UnpicklingError(f"refusing to load {module}.{name}")


def _npz_entry(archive: zipfile.ZipFile, name: str) -> object:
    raw = io.BytesIO(archive.read(name + ".npy"))
    version = np.lib.format.read_magic(raw)
    if version == (1, 0):
        shape, _, dtype = np.lib.format.read_array_header_1_0(raw)
    else:
        shape, _, dtype = np.lib.format.read_array_header_2_0(raw)
    if not dtype.hasobject:
        raw.seek(0)
        return np.lib.format.read_array(raw)
    value = _ArrayUnpickler(raw).load()
    if shape == () and isinstance(value, np.ndarray):
        return value.item()
    return value


def _columns(stored: dict, properties: dict) -> dict[str, np.ndarray]:
    out = {}
    for prop in sorted(stored):
        a = np.asarray(stored[prop])
        stride = int((properties.get(prop) or {}).get("stride", 1) or 1)
        out[str(prop)] = a.reshape(-1, stride) if stride > 1 else a
    return out


def _read_npz(path: str) -> tuple[dict, dict, dict]:
    with zipfile.ZipFile(path) as archive:
        files = {n[:-4] for n in archive.namelist() if n.endswith(".npy")}
        if "version" not in files:
            raise ValueError(f"{path}: not a PySPH output file (no version entry)")
        version = int(np.asarray(_npz_entry(archive, "version")))
        if version != 2:
            raise ValueError(
                f"{path}: PySPH output version {version}; without PySPH only version 2 (PySPH "
                "1.0) is read: install pysph to read it"
            )
        particles = _npz_entry(archive, "particles")
        solver_data = _npz_entry(archive, "solver_data")
    columns, constants = {}, {}
    for name, info in particles.items():
        columns[name] = _columns(info["arrays"], info.get("properties", {}))
        constants[name] = {k: np.asarray(v) for k, v in info.get("constants", {}).items()}
    return columns, constants, dict(solver_data)


def _read_hdf5(path: str) -> tuple[dict, dict, dict]:
    try:
        import h5py
    except ImportError:
        raise ImportError(
            f"{path}: reading PySPH's .hdf5 output needs h5py (pip install h5py) or PySPH"
        ) from None
    columns, constants = {}, {}
    with h5py.File(path, "r") as f:
        if "particles" not in f or "solver_data" not in f:
            raise ValueError(f"{path}: not a PySPH output file (no particles/solver_data)")
        solver_data = {str(k): v for k, v in f["solver_data"].attrs.items()}
        for name, group in f["particles"].items():
            stored, props = {}, {}
            for prop, ds in group["arrays"].items():
                if bool(ds.attrs.get("stored", True)):
                    stored[prop] = ds[()]
                    props[prop] = {"stride": ds.attrs.get("stride", 1)}
            columns[name] = _columns(stored, props)
            constants[name] = {str(k): np.asarray(v[()]) for k, v in group["constants"].items()}
    return columns, constants, solver_data


def _read_with_pysph(path: str) -> tuple[dict, dict, dict]:
    from pysph.solver.utils import load

    data = load(path)
    columns, constants = {}, {}
    for name, pa in data["arrays"].items():
        stored = {p: np.array(pa.get(p)) for p in pa.output_property_arrays}
        props = {p: {"stride": pa.stride.get(p, 1)} for p in stored}
        columns[name] = _columns(stored, props)
        constants[name] = {k: np.array(pa.get(k)) for k in pa.constants}
    return columns, constants, dict(data["solver_data"])


def _pysph_available() -> bool:
    try:
        import pysph.solver.utils  # noqa: F401
    except ImportError:
        return False
    return True


def read_pysph(
    path: str | os.PathLike[str],
    *,
    kernel: object | None = None,
    radius_scale: float | None = None,
    use_pysph: bool | None = None,
) -> PySPHOutput:
    """Read a PySPH output file (what ``pysph.solver.utils.dump`` writes), ``.npz`` or ``.hdf5``.

    Parameters
    ----------
    path : str or os.PathLike
        A PySPH output file, ``<fname>_<count>.npz`` or ``<fname>_<count>.hdf5``.
    kernel : str or PySPH kernel, optional
        The kernel the run used: its PySPH class name (``"WendlandQuintic"``, ``"CubicSpline"``,
        ``"QuinticSpline"``, ``"Gaussian"``, ...) or a kernel object with ``radius_scale``.
        PySPH's output files do not record the kernel; without ``kernel`` and
        ``radius_scale`` it is taken from ``--kernel`` in the run's ``<fname>.info`` beside the
        file (PySPH writes the command line there), and without that this is a ``ValueError``:
        pass one of them.
    radius_scale : float, optional
        The kernel's support in smoothing lengths (2 for the cubic spline and the Wendland
        kernels, 3 for the quintic spline and the Gaussian); instead of, or checked against,
        ``kernel``.
    use_pysph : bool, optional
        True: read with PySPH's own ``pysph.solver.utils.load``; False: with NumPy (``.npz``) or
        h5py (``.hdf5``); None (default): PySPH when it is importable.

    Returns
    -------
    PySPHOutput
        ``arrays`` by name (``out["fluid"]``, ``out["boundary"]``), each a ``PySPHArray`` with
        ``columns`` (every stored property, PySPH's ``h`` = smoothing length among them),
        ``constants``, ``h`` (the support radius in this project's convention,
        ``radius_scale * columns["h"]``), ``positions(dim)``, ``volumes`` (m/rho) and
        ``as_boundary(dim)``; ``solver_data`` (``t``, ``dt``, ``count``), ``kernel``,
        ``radius_scale`` and ``sphmoments_kernel`` (the sphmoments kernel of the same shape).
        Lengths are in the file's units.

    Raises
    ------
    ValueError
        Not a PySPH output file, an unknown extension, an unknown kernel, no kernel given or
        recorded, an array without ``h``.
    FileNotFoundError
        A missing file.
    ImportError
        A ``.hdf5`` file without h5py (and without PySPH).
    """
    path = os.fspath(path)
    lower = path.lower()
    if not lower.endswith((".npz", ".hdf5")):
        raise ValueError(f"{path}: a PySPH output file ends with .npz or .hdf5")
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path}: No such file or directory")
    name, scale = _resolve_kernel(path, kernel, radius_scale)
    if use_pysph is None:
        use_pysph = _pysph_available()
    try:
        if use_pysph:
            columns, constants, solver_data = _read_with_pysph(path)
        elif lower.endswith(".npz"):
            columns, constants, solver_data = _read_npz(path)
        else:
            columns, constants, solver_data = _read_hdf5(path)
    except (ValueError, ImportError, FileNotFoundError):
        raise
    except Exception as e:  # a damaged archive or file: zipfile, pickle, h5py, KeyError, ...
        raise ValueError(f"{path}: not a readable PySPH output file ({type(e).__name__}: {e})")
    arrays = {}
    for array_name in sorted(columns):
        cols = columns[array_name]
        if "h" not in cols:
            raise ValueError(f"{path}: particle array {array_name!r} stores no h")
        h = scale * np.asarray(cols["h"], dtype=np.float64)
        arrays[array_name] = PySPHArray(array_name, cols, constants[array_name], h)
    solver_data = {
        str(k): v.item() if isinstance(v, np.generic) else v for k, v in solver_data.items()
    }
    sph_kernel = PYSPH_KERNELS.get(name, (None, None))[1] if name is not None else None
    return PySPHOutput(arrays, solver_data, name, scale, sph_kernel)
