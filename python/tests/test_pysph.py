"""read_pysph: PySPH's own output files (python/tests/data/pysph, written by PySPH 1.0b2)."""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import numpy as np
import pytest
import sphmoments

DATA = Path(__file__).resolve().parent / "data" / "pysph"
NPZ = DATA / "dam_break_2d_00026.npz"
HDF5 = DATA / "dam_break_2d_00026.hdf5"
VTU_FLUID = DATA / "dam_break_2d_fluid_00026.vtu"
VTU_WALL = DATA / "dam_break_2d_boundary_00026.vtu"
COMPUTED = ["id", "x", "y", "n_h", "sum_r", "det_err", "lambda_min"] + [
    f"m{i}{j}" for i in range(3) for j in range(3)
]


def assert_same_output(a: sphmoments.PySPHOutput, b: sphmoments.PySPHOutput) -> None:
    assert list(a.arrays) == list(b.arrays) == ["boundary", "fluid"]
    assert a.solver_data == b.solver_data
    for name in a.arrays:
        x, y = a[name], b[name]
        assert list(x.columns) == list(y.columns)
        for c in x.columns:
            assert x.columns[c].dtype == y.columns[c].dtype, (name, c)
            assert np.array_equal(x.columns[c], y.columns[c]), (name, c)
        assert list(x.constants) == list(y.constants)
        for c in x.constants:
            assert np.array_equal(x.constants[c], y.constants[c]), (name, c)
        assert np.array_equal(x.h, y.h)


@pytest.mark.parametrize("use_pysph", [False, None])
def test_npz_and_hdf5_give_identical_arrays(use_pysph):
    pytest.importorskip("h5py")
    a = sphmoments.read_pysph(NPZ, use_pysph=use_pysph)
    b = sphmoments.read_pysph(HDF5, use_pysph=use_pysph)
    assert_same_output(a, b)
    assert len(a["fluid"]) == 231 and len(a["boundary"]) == 532
    assert a.solver_data["count"] == 26 and a.time == pytest.approx(0.003)
    # the properties PySPH's WCSPH scheme writes, x, y, z among them
    assert {"x", "y", "z", "u", "v", "w", "m", "rho", "p", "h"} <= set(a["fluid"].columns)


def test_pysph_load_gives_the_same_arrays():
    pytest.importorskip("pysph")
    for path in (NPZ, HDF5):
        assert_same_output(
            sphmoments.read_pysph(path, use_pysph=True),
            sphmoments.read_pysph(path, use_pysph=False),
        )


def test_kernel_and_support_radius():
    out = sphmoments.read_pysph(NPZ)
    # recorded as --kernel in dam_break_2d.info beside the file
    assert (out.kernel, out.radius_scale, out.sphmoments_kernel) == (
        "WendlandQuintic", 2.0, "wendland-c2")
    fluid = out["fluid"]
    # PySPH's h is the smoothing length 1.3 dx = 0.13 at t = 0 (updated from the density since)
    assert np.all(np.abs(fluid.columns["h"] - 0.13) < 1e-3)
    assert np.array_equal(fluid.h, 2.0 * fluid.columns["h"])
    assert np.array_equal(fluid.volumes, fluid.columns["m"] / fluid.columns["rho"])


def test_kernel_table_matches_pysph():
    kernels = pytest.importorskip("pysph.base.kernels")
    from sphmoments._pysph import PYSPH_KERNELS

    for name, (scale, _) in PYSPH_KERNELS.items():
        assert getattr(kernels, name)().radius_scale == scale, name


def test_without_a_recorded_kernel_it_must_be_given(tmp_path):
    path = tmp_path / NPZ.name  # no .info beside it
    shutil.copy(NPZ, path)
    with pytest.raises(ValueError, match="does not record the kernel.*kernel=.*radius_scale="):
        sphmoments.read_pysph(path)
    q = sphmoments.read_pysph(path, kernel="QuinticSpline")
    assert (q.radius_scale, q.sphmoments_kernel) == (3.0, "quintic-spline")
    assert np.array_equal(q["fluid"].h, 3.0 * q["fluid"].columns["h"])
    r = sphmoments.read_pysph(path, radius_scale=2)
    assert (r.kernel, r.radius_scale, r.sphmoments_kernel) == (None, 2.0, None)
    with pytest.raises(ValueError, match="contradicts"):
        sphmoments.read_pysph(path, kernel="Gaussian", radius_scale=2)
    with pytest.raises(ValueError, match="unknown PySPH kernel"):
        sphmoments.read_pysph(path, kernel="Wendland")
    with pytest.raises(ValueError, match="radius_scale must be"):
        sphmoments.read_pysph(path, radius_scale=-1.0)
    # the argument wins over the recorded kernel
    assert sphmoments.read_pysph(NPZ, kernel="CubicSpline").kernel == "CubicSpline"


def brute_force_neighbours(pos: np.ndarray, h: np.ndarray, n_out: int) -> np.ndarray:
    """Neighbours b != a with r_ab < h_ab = (h_a + h_b)/2 of the first n_out particles."""
    d = np.linalg.norm(pos[:n_out, None, :] - pos[None, :, :], axis=2)
    hab = 0.5 * (h[:n_out, None] + h[None, :])
    inside = d < hab
    inside[np.arange(n_out), np.arange(n_out)] = False
    return inside.sum(axis=1)


@pytest.mark.parametrize("path", [NPZ, HDF5], ids=["npz", "hdf5"])
def test_moments_equal_the_vtu_route(cli, tmp_path, path):
    if path == HDF5:
        pytest.importorskip("h5py")
    out = sphmoments.read_pysph(path)
    fluid, wall = out["fluid"], out["boundary"]
    r = sphmoments.moments(fluid.columns, h=fluid.h, dim=2, kernel=out.sphmoments_kernel,
                           boundary=wall.as_boundary(2))
    # the command line on the .vtu files `pysph dump_vtk` wrote from the same output
    cli("moments", "-i", VTU_FLUID, "--boundary", VTU_WALL, "--dim", "2", "--kernel",
        "wendland-c2", "--smoothing-length-from", "h", "--support-factor", "2",
        "-o", tmp_path / "m.npz")
    with np.load(tmp_path / "m.npz") as f:
        expected = {n: f[n] for n in COMPUTED}
    # the package reading the same .vtu files
    t, tw = sphmoments.read(VTU_FLUID), sphmoments.read(VTU_WALL)
    r_vtu = sphmoments.moments(
        t, smoothing_length="h", support_factor=2, dim=2,
        boundary={"positions": np.column_stack([tw["x"], tw["y"]]),
                  "volumes": tw["m"] / tw["rho"], "smoothing_length": tw["h"]})
    # Bitwise: the .vtu holds PySPH's float64 values unchanged, V = m/rho and h = 2 h_s are
    # single correctly rounded operations on either route, and the sums run in the same order.
    for name in COMPUTED:
        assert np.array_equal(r[name], expected[name]), name
        assert np.array_equal(r_vtu[name], expected[name]), name
    # the support radius is 2 h_pysph: the neighbour counts, by brute force
    pos = np.vstack([fluid.positions(2), wall.positions(2)])
    h = np.concatenate([2.0 * fluid.columns["h"], 2.0 * wall.columns["h"]])
    assert np.array_equal(r["n_h"], brute_force_neighbours(pos, h, len(fluid)))
    assert r["n_h"].min() > 5  # interior particles have about 20


def test_errors(tmp_path, monkeypatch):
    with pytest.raises(FileNotFoundError):
        sphmoments.read_pysph(tmp_path / "missing_00001.npz", radius_scale=2)
    with pytest.raises(ValueError, match=r"\.npz or \.hdf5"):
        sphmoments.read_pysph(VTU_FLUID, radius_scale=2)
    bad = tmp_path / "bad_00001.npz"
    bad.write_bytes(b"PK\x03\x04 not a zip archive")
    with pytest.raises(ValueError, match="not a readable PySPH output file"):
        sphmoments.read_pysph(bad, radius_scale=2, use_pysph=False)
    other = tmp_path / "other_00001.npz"
    np.savez(other, x=np.zeros(3))
    with pytest.raises(ValueError, match="not a PySPH output file"):
        sphmoments.read_pysph(other, radius_scale=2, use_pysph=False)
    # a pickle naming anything but NumPy's array classes is refused, not run
    evil = tmp_path / "evil_00001.npz"
    np.savez(evil, version=2, particles=np.array({"fluid": print}, dtype=object),
             solver_data=np.array({}, dtype=object))
    with pytest.raises(ValueError, match="refusing to load builtins.print"):
        sphmoments.read_pysph(evil, radius_scale=2, use_pysph=False)
    monkeypatch.setitem(sys.modules, "h5py", None)
    with pytest.raises(ImportError, match="needs h5py"):
        sphmoments.read_pysph(HDF5, use_pysph=False)
