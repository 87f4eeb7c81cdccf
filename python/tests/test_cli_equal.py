"""The package's results equal the command line's output bit for bit."""

from __future__ import annotations

import numpy as np
import pytest
import sphmoments
from conftest import assert_columns_equal, positions_of, read_csv


def generated(cli, tmp_path, dim, *args):
    """A set made by `sphmoments generate` and by `sphmoments.generate`; both must agree."""
    path = tmp_path / f"set{dim}.csv"
    cli("generate", *args, "--dim", dim, "-o", path)
    return path, read_csv(path)


@pytest.mark.parametrize(
    "dim,args,kwargs",
    [
        (2, ["jittered", "--dx", 0.05, "--extent", "1,1", "--seed", 7,
             "--free-surface", "ball:0.5,0.5:0.4"],
         dict(arrangement="jittered", dx=0.05, extent=[1, 1], seed=7,
              free_surface=["ball:0.5,0.5:0.4"])),
        (3, ["fcc", "--dx", 0.1, "--extent", "0.6,0.6,0.6", "--remove-fraction", 0.1],
         dict(arrangement="fcc", dx=0.1, extent=[0.6, 0.6, 0.6], remove_fraction=0.1)),
        (2, ["poisson", "--dx", 0.05, "--extent", "0.5,0.5", "--add-fraction", 0.05],
         dict(arrangement="poisson", dx=0.05, extent=[0.5, 0.5], add_fraction=0.05)),
        (2, ["cartesian", "--dx", 0.05, "--extent", "1,0.5", "--two-resolution", 0.07,
             "--perturb-region", "0.1,0.1,0.3,0.3"],
         dict(arrangement="cartesian", dx=0.05, extent=[1, 0.5], two_resolution=0.07,
              perturb_region=[0.1, 0.1, 0.3, 0.3])),
    ],
)
def test_generate_equals_cli(cli, tmp_path, dim, args, kwargs):
    _, expected = generated(cli, tmp_path, dim, *args)
    result = sphmoments.generate(dim=dim, **kwargs)
    assert list(result) == list(expected)
    assert_columns_equal(result, expected)


@pytest.mark.parametrize("dim,kernel,h,cheap", [
    (2, "wendland-c2", 0.15, False),
    (2, "quintic-spline", 0.16, True),
    (3, "cubic-spline", 0.3, True),
    (3, "gaussian", 0.25, False),
])
def test_moments_equals_cli(cli, tmp_path, dim, kernel, h, cheap):
    extent = "1,1" if dim == 2 else "0.8,0.8,0.8"
    dx = 0.05 if dim == 2 else 0.1
    src, cols = generated(cli, tmp_path, dim, "jittered", "--dx", dx, "--extent", extent)
    out = tmp_path / "m.csv"
    cli("moments", "-i", src, "--dim", dim, "--kernel", kernel, "--h", h,
        *(["--cheap"] if cheap else []), "-o", out)
    expected = read_csv(out)
    result = sphmoments.moments(positions_of(cols, dim), cols["volume"], h,
                                kernel=kernel, cheap=cheap)
    names = [n for n in result if n != "matrix"]
    assert names == list(expected)[: len(names)]
    assert ("det_err_con" in result) == cheap
    assert_columns_equal(result, expected)
    n, s = len(result["id"]), dim + 1
    assert result["matrix"].shape == (n, s, s)
    for i in range(s):
        for j in range(s):
            assert np.array_equal(result["matrix"][:, i, j], result[f"m{i}{j}"])


def wall_case(cli, tmp_path, dim=2):
    """A lattice block on three wall layers: fluid and wall files, and their columns."""
    extent = "1,1" if dim == 2 else "0.5,0.5,0.5"
    dx = 0.05 if dim == 2 else 0.1
    _, cols = generated(cli, tmp_path, dim, "cartesian", "--dx", dx, "--extent", extent)
    up = "xyz"[dim - 1]
    wall = cols[up] < 3 * dx
    fluid_cols = {k: v[~wall] for k, v in cols.items()}
    wall_cols = {k: v[wall] for k, v in cols.items()}
    fluid_cols["hs"] = np.full(np.count_nonzero(~wall), 1.5 * dx) + 0.01 * dx * np.sin(
        np.arange(np.count_nonzero(~wall)))
    wall_cols["hs"] = np.full(np.count_nonzero(wall), 1.5 * dx)
    fluid, walls = tmp_path / "fluid.csv", tmp_path / "wall.csv"
    sphmoments.write(fluid, fluid_cols)
    sphmoments.write(walls, wall_cols)
    return fluid, walls, read_csv(fluid), read_csv(walls), dx


@pytest.mark.parametrize("dim", [2, 3])
def test_boundary_equals_cli(cli, tmp_path, dim):
    fluid, walls, f, w, dx = wall_case(cli, tmp_path, dim)
    h = 3.1 * dx
    out = tmp_path / "m.csv"
    cli("moments", "-i", fluid, "--boundary", walls, "--dim", dim, "--h", h, "--cheap",
        "-o", out)
    expected = read_csv(out)
    result = sphmoments.moments(
        positions_of(f, dim), f["volume"], h, cheap=True,
        boundary={"positions": positions_of(w, dim), "volumes": w["volume"]})
    assert_columns_equal(result, expected)
    assert len(result["id"]) == len(f["x"])
    # the tuple form is the same
    again = sphmoments.moments(positions_of(f, dim), f["volume"], h, cheap=True,
                               boundary=(positions_of(w, dim), w["volume"]))
    assert_columns_equal(again, expected)


def test_smoothing_length_per_particle_equals_cli(cli, tmp_path):
    fluid, walls, f, w, _ = wall_case(cli, tmp_path)
    out = tmp_path / "m.csv"
    cli("moments", "-i", fluid, "--boundary", walls, "--dim", 2, "--smoothing-length-from",
        "hs", "--support-factor", 2, "-o", out)
    expected = read_csv(out)
    result = sphmoments.moments(
        positions_of(f, 2), f["volume"], smoothing_length=f["hs"], support_factor=2,
        boundary={"positions": positions_of(w, 2), "volumes": w["volume"],
                  "smoothing_length": w["hs"]})
    assert_columns_equal(result, expected)
    # h per particle as support radii gives the same
    again = sphmoments.moments(positions_of(f, 2), f["volume"], 2 * f["hs"],
                               boundary=(positions_of(w, 2), w["volume"], 2 * w["hs"]))
    assert_columns_equal(again, expected)


@pytest.mark.parametrize("method", ["paper", "marrone", "both"])
def test_classify_equals_cli(cli, tmp_path, method):
    fluid, walls, f, w, dx = wall_case(cli, tmp_path)
    h = 3.1 * dx
    out = tmp_path / "c.csv"
    cli("classify", "-i", fluid, "--boundary", walls, "--dim", 2, "--h", h,
        "--surface-method", method, "--surface-drop", 0.25, "--coarsen-margin", 0.4, "-o", out)
    expected = read_csv(out)
    result = sphmoments.classify(
        positions_of(f, 2), f["volume"], h, surface_method=method, surface_drop=0.25,
        coarsen_margin=0.4, boundary=(positions_of(w, 2), w["volume"]))
    names = [n for n in result if n != "matrix"]
    assert names == list(expected)[: len(names)]
    assert "free_surface" in names and result["free_surface"].dtype == np.uint32
    assert_columns_equal(result, expected)


def test_classify_3d_without_boundary_equals_cli(cli, tmp_path):
    src, cols = generated(cli, tmp_path, 3, "cartesian", "--dx", 0.1, "--extent",
                          "0.8,0.8,0.8", "--free-surface", "ball:0.4,0.4,0.4:0.35")
    out = tmp_path / "c.csv"
    cli("classify", "-i", src, "--dim", 3, "--h", 0.31, "-o", out)
    result = sphmoments.classify(positions_of(cols, 3), cols["volume"], 0.31)
    assert_columns_equal(result, read_csv(out))


def test_periodic_equals_cli(cli, tmp_path):
    src, cols = generated(cli, tmp_path, 2, "cartesian", "--dx", 0.05, "--extent", "1,0.5")
    out = tmp_path / "m.csv"
    cli("classify", "-i", src, "--dim", 2, "--h", 0.155, "--periodic", "x,y",
        "--domain", "0,1", "--domain", "0,0.5", "-o", out)
    result = sphmoments.classify(positions_of(cols, 2), cols["volume"], 0.155,
                                 periodic="x,y", domain=[(0, 1), (0, 0.5)])
    assert_columns_equal(result, read_csv(out))
    assert not result["free_surface"].any()
    same = sphmoments.classify(positions_of(cols, 2), cols["volume"], 0.155,
                               periodic=["x", "y"], domain=[(0, 1), (0, 0.5)])
    assert_columns_equal(same, result)


def test_written_csv_equals_cli_bytes(cli, tmp_path):
    src, cols = generated(cli, tmp_path, 2, "hexagonal", "--dx", 0.05, "--extent", "1,1")
    plain = tmp_path / "plain.csv"
    sphmoments.write(plain, {k: cols[k] for k in ("x", "y", "volume")})
    out = tmp_path / "cli.csv"
    cli("moments", "-i", plain, "--dim", 2, "--h", 0.15, "--cheap", "-o", out)
    mine = tmp_path / "py.csv"
    sphmoments.write(mine, sphmoments.moments(positions_of(cols, 2), cols["volume"], 0.15,
                                              cheap=True))
    assert mine.read_bytes() == out.read_bytes()
