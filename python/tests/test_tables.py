"""Particles given as a table (a dict of columns, as read() returns): volumes from named or
recognised columns, boundary rows by a column's value and the other columns carried through,
each equal to the command line's output."""

from __future__ import annotations

import numpy as np
import pytest
import sphmoments
from conftest import assert_columns_equal, read_csv


def tank(tmp_path, dim=2):
    """A lattice with a wall tag, mass and density, an integer and a text column, written as
    CSV (text columns kept) and VTU."""
    dx = 0.05 if dim == 2 else 0.1
    extent = [1.0, 0.6] if dim == 2 else [0.6, 0.6, 0.6]
    g = sphmoments.generate("jittered", dim, dx, extent, seed=5)
    n = len(g["x"])
    up = "xyz"[dim - 1]
    wall = (g[up] < 3 * dx).astype(np.int64)
    rng = np.random.default_rng(1)
    rho = 1000.0 * (1 + 0.01 * rng.standard_normal(n))
    cols = {a: g[a] for a in "xyz"[:dim]}
    cols.update({
        "Type": wall,
        "Rhop": rho,
        "Mass": g["volume"] * rho,
        "hs": 0.65 * dx * (1 + 0.05 * np.sin(np.arange(n))),
        "pressure": rng.uniform(0, 10, n),
        "phase": np.where(wall == 1, "wall", "water"),
    })
    path = tmp_path / "tank.csv"
    sphmoments.write(path, cols)
    return path, cols, dx


def test_read_keeps_integer_csv_columns(tmp_path):
    path, cols, _ = tank(tmp_path)
    t = sphmoments.read(path)
    assert t["Type"].dtype == np.int64 and np.array_equal(t["Type"], cols["Type"])
    assert t["Rhop"].dtype == np.float64 and t["phase"].dtype.kind == "U"
    mixed = tmp_path / "mixed.csv"
    mixed.write_text("a,b,c\n1,1.0,-3\n2,2,4\n")
    m = sphmoments.read(mixed)
    assert m["a"].dtype == np.int64 and m["b"].dtype == np.float64
    assert m["c"].tolist() == [-3, 4]


@pytest.mark.parametrize("flags,kwargs", [
    ([], {}),  # recognised names: Mass and Rhop
    (["--mass-from", "Mass", "--density-from", "Rhop"],
     dict(mass_from="Mass", density_from="Rhop")),
    (["--boundary-where", "Type=1"], dict(boundary_where="Type=1")),
    (["--boundary-where", "phase=wall", "--smoothing-length-from", "hs", "--support-factor", 2],
     dict(boundary_where="phase=wall", smoothing_length="hs", support_factor=2)),
])
def test_table_equals_cli(cli, tmp_path, flags, kwargs):
    path, cols, dx = tank(tmp_path)
    h = {} if "smoothing_length" in kwargs else {"h": 3.1 * dx}
    out = tmp_path / "c.csv"
    cli("classify", "-i", path, "--dim", 2, *(["--h", h["h"]] if h else []), *flags,
        "-o", out)
    expected = read_csv(out)
    result = sphmoments.classify(sphmoments.read(path), **h, **kwargs)
    names = [n for n in result if n != "matrix"]
    assert names == list(expected), "the columns and their order are the command's"
    assert_columns_equal(result, expected, [n for n in names if n != "phase"])
    assert np.array_equal(result["phase"], expected["phase"])
    assert result["Type"].dtype == np.int64, "carried columns keep their dtype"
    if "boundary_where" in kwargs:
        assert not result["Type"].any(), "boundary rows are not output"


def test_volume_from_and_3d_vtu_equal_cli(cli, tmp_path):
    path, cols, dx = tank(tmp_path, 3)
    cols = dict(cols, V=cols["Mass"] / cols["Rhop"])
    del cols["phase"]
    vtu = tmp_path / "tank.vtu"
    sphmoments.write(vtu, cols)
    out = tmp_path / "m.csv"
    cli("moments", "-i", vtu, "--dim", 3, "--h", 3.1 * dx, "--volume-from", "V",
        "--boundary-where", "Type=1", "--cheap", "-o", out)
    expected = read_csv(out)
    result = sphmoments.moments(sphmoments.read(vtu), h=3.1 * dx, volume_from="V",
                                boundary_where="Type=1", cheap=True)
    assert [n for n in result if n != "matrix"] == list(expected)
    assert_columns_equal(result, expected)


def test_table_errors(tmp_path):
    path, cols, dx = tank(tmp_path)
    t = sphmoments.read(path)
    with pytest.raises(ValueError, match="boundary_where needs NAME=V"):
        sphmoments.moments(t, h=0.15, boundary_where="Type")
    with pytest.raises(ValueError, match="names the column `kind`, which the table does not"):
        sphmoments.moments(t, h=0.15, boundary_where="kind=1")
    with pytest.raises(ValueError, match="no point-data array `V`"):
        sphmoments.moments(t, h=0.15, volume_from="V")
    with pytest.raises(ValueError, match="not both"):
        sphmoments.moments(t, h=0.15, volume_from="V", mass_from="Mass")
    with pytest.raises(ValueError, match="give the particles as a table"):
        sphmoments.moments(np.zeros((4, 2)), 0.1, 0.15, volume_from="V")
    with pytest.raises(ValueError, match="no volume"):
        sphmoments.moments({"x": t["x"], "y": t["y"]}, h=0.15)
    # a scalar volume for a table without volume columns, as --volume
    a = sphmoments.moments({"x": t["x"], "y": t["y"]}, 2.5e-3, 0.15)
    b = sphmoments.moments(np.column_stack([t["x"], t["y"]]), 2.5e-3, 0.15)
    assert_columns_equal(a, b)


def test_boundary_where_and_boundary_file_equal_cli(cli, tmp_path):
    """Tagged rows and a second boundary set together, in the command line's order (tagged
    rows first)."""
    path, cols, dx = tank(tmp_path)
    top = {"x": cols["x"][cols["y"] < 2 * dx], "y": cols["y"][cols["y"] < 2 * dx] + 0.65}
    top["volume"] = np.full(len(top["x"]), dx * dx)
    lid = tmp_path / "lid.csv"
    sphmoments.write(lid, top)
    out = tmp_path / "m.csv"
    cli("moments", "-i", path, "--dim", 2, "--h", 3.1 * dx, "--boundary-where", "Type=1",
        "--boundary", lid, "-o", out)
    result = sphmoments.moments(
        sphmoments.read(path), h=3.1 * dx, boundary_where="Type=1",
        boundary=(np.column_stack([top["x"], top["y"]]), top["volume"]))
    expected = read_csv(out)
    assert_columns_equal(result, expected, [n for n in result if n not in ("matrix", "phase")])
