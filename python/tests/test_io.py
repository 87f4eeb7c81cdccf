"""read/write round trips per format."""

from __future__ import annotations

import numpy as np
import pytest
import sphmoments


def result(dim: int) -> dict:
    s = sphmoments.generate("jittered", dim, 0.1, [1.0] * dim)
    pos = np.column_stack([s[a] for a in "xyz"[:dim]])
    return sphmoments.classify(pos, s["volume"], 0.31)


@pytest.mark.parametrize("ext", ["csv", "vtu", "npz"])
@pytest.mark.parametrize("dim", [2, 3])
def test_round_trip(tmp_path, ext, dim):
    cols = result(dim)
    path = tmp_path / f"r.{ext}"
    assert sphmoments.write(path, cols) == []
    back = sphmoments.read(path)
    names = [n for n in cols if n != "matrix"]
    assert list(back) == names
    for n in names:
        assert np.array_equal(back[n], cols[n]), n
    if ext == "npz":
        assert back["n_h"].dtype == np.uint32 and back["x"].dtype == np.float64


def test_text_columns(tmp_path):
    cols = {"x": np.array([0.0, 1.5]), "y": np.array([2.0, 3.25]),
            "name": np.array(["a", "b"]), "flag": np.array([True, False])}
    csv_path, vtu_path = tmp_path / "t.csv", tmp_path / "t.vtu"
    assert sphmoments.write(csv_path, cols) == []
    back = sphmoments.read(csv_path)
    assert list(back["name"]) == ["a", "b"] and list(back["flag"]) == [1.0, 0.0]
    assert sphmoments.write(vtu_path, cols) == ["name"]
    back = sphmoments.read(vtu_path)
    assert list(back) == ["x", "y", "flag"]


def test_points_of_a_foreign_vtu_become_columns(tmp_path):
    path = tmp_path / "p.vtu"
    sphmoments.write(path, {"x": np.array([0.0, 1.0]), "y": np.array([0.5, 2.0]),
                            "rho": np.array([1000.0, 1001.0])})
    back = sphmoments.read(path)
    assert list(back) == ["x", "y", "rho"]


def test_legacy_vtk_is_read(tmp_path):
    path = tmp_path / "p.vtk"
    path.write_text(
        "# vtk DataFile Version 3.0\nparticles\nASCII\nDATASET POLYDATA\n"
        "POINTS 2 double\n0 0 0\n0.5 0.25 0\nPOINT_DATA 2\nSCALARS Mass double 1\n"
        "LOOKUP_TABLE default\n1 2\n")
    back = sphmoments.read(path)
    assert list(back) == ["x", "y", "z", "Mass"]
    assert list(back["y"]) == [0.0, 0.25] and list(back["Mass"]) == [1.0, 2.0]


@pytest.mark.parametrize("ext", ["csv", "vtu", "npz"])
def test_negative_and_large_integers_are_written(tmp_path, ext):
    n = np.array([-3, 0, 7, -(2**53), 2**53], dtype=np.int64)
    big = np.array([0, 1, 2**32, 5, 2**40], dtype=np.uint64)  # beyond uint32
    small = np.array([0, 1, 2, 2**32 - 1, 4], dtype=np.int64)  # counts, as before
    cols = {"x": np.arange(5.0), "y": np.zeros(5), "n": n, "big": big, "small": small}
    path = tmp_path / f"i.{ext}"
    assert sphmoments.write(path, cols) == []
    back = sphmoments.read(path)
    for name in ("n", "big", "small"):
        assert np.array_equal(back[name], cols[name]), name  # every value exact
    if ext == "csv":
        rows = path.read_text().splitlines()
        assert rows[1].split(",")[2:5] == ["-3", "0", "0"]
        assert rows[4].split(",")[2] == str(-(2**53))
        assert back["n"].dtype == np.int64  # integer literals again
    if ext == "npz":
        assert back["n"].dtype == np.float64 and back["small"].dtype == np.uint32
