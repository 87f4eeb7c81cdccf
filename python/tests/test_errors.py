"""Bad input raises ValueError with the command line's message."""

from __future__ import annotations

import numpy as np
import pytest
import sphmoments

LATTICE = np.array([[i * 0.1, j * 0.1] for i in range(10) for j in range(10)])


@pytest.mark.parametrize("positions,match", [
    (np.zeros((5, 4)), r"shape \(N, 2\) or \(N, 3\), got \[5, 4\]"),
    (np.zeros(6), r"shape \(N, 2\) or \(N, 3\), got \[6\]"),
    ([[0.0, np.nan], [1.0, 1.0]], "particle 0 has a non-finite coordinate"),
])
def test_bad_positions(positions, match):
    with pytest.raises(ValueError, match=match):
        sphmoments.moments(positions, 0.01, 0.3)


@pytest.mark.parametrize("kwargs,match", [
    (dict(h=-0.3), "h must be a positive length, got -0.3"),
    (dict(h=float("nan")), "h must be a positive length, got NaN"),
    (dict(h=0.3, kernel="spline"), "unknown kernel `spline`"),
    (dict(), "give h, or smoothing_length with support_factor"),
    (dict(smoothing_length=0.1), "smoothing_length needs support_factor"),
    (dict(h=0.3, support_factor=2.0), "support_factor goes with smoothing_length"),
    (dict(h=0.3, smoothing_length=0.1, support_factor=2.0), "not both"),
    (dict(smoothing_length=0.1, support_factor=-2.0), "support_factor must be positive"),
    (dict(h=np.full(99, 0.3)), "99 support radii for 100 particles"),
    (dict(h=np.r_[np.full(99, 0.3), -1.0]), "particle 99 has an invalid support radius -1"),
    (dict(h=0.3, threads=0), "threads must be at least 1"),
    (dict(h=0.3, periodic="x"), r"periodic names 1 axes but 0 domain"),
    (dict(h=0.3, periodic="q", domain=[(0, 1)]), "periodic: `q` is not an axis of 2D data"),
    (dict(h=0.3, periodic="x", domain=[(0, 0.5)]), "periodic: .*shorter than 2h"),
    (dict(h=0.3, boundary=(np.zeros((2, 3)), 0.01)), "boundary positions are 3D"),
    (dict(h=0.3, boundary={"positions": np.zeros((2, 2))}), "boundary needs the key `volumes`"),
    (dict(h=0.3, boundary=(np.zeros((2, 2)), 0.01, 0.3)), "the boundary has its own h"),
    (dict(h=np.full(100, 0.3), boundary=(np.zeros((2, 2)), 0.01)), "the boundary needs"),
])
def test_bad_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        sphmoments.moments(LATTICE, 0.01, **kwargs)


def test_bad_volumes():
    with pytest.raises(ValueError, match="volumes must be positive, got -1"):
        sphmoments.moments(LATTICE, -1.0, 0.3)
    with pytest.raises(ValueError, match="volumes has 3 values for 100 particles"):
        sphmoments.moments(LATTICE, [0.01, 0.01, 0.01], 0.3)
    with pytest.raises(ValueError, match="particle 1 has an invalid volume -0.01"):
        sphmoments.moments(LATTICE, np.r_[0.01, -0.01, np.full(98, 0.01)], 0.3)


def test_too_many_neighbours_unless_forced():
    with pytest.raises(ValueError, match=r"is h in the unit of the positions\? Pass force=True"):
        sphmoments.moments(LATTICE, 0.01, 5.0)
    with pytest.raises(ValueError, match=r"is h in mm"):
        sphmoments.classify(LATTICE, 0.01, 50.0)
    r = sphmoments.moments(LATTICE, 0.01, 5.0, force=True)
    assert (r["n_h"] == 99).all()


def test_too_few_neighbours_warns():
    with pytest.warns(UserWarning, match="the moments will be far from the identity"):
        sphmoments.moments(LATTICE, 0.01, 0.11)


def test_bad_criterion_and_generator_arguments():
    with pytest.raises(ValueError, match="unknown surface method `edge`"):
        sphmoments.classify(LATTICE, 0.01, 0.3, surface_method="edge")
    with pytest.raises(ValueError, match="surface_drop|surface drop"):
        sphmoments.classify(LATTICE, 0.01, 0.3, surface_drop=2.0)
    with pytest.raises(ValueError, match="unknown arrangement `square`"):
        sphmoments.generate("square", 2, 0.1, [1, 1])
    with pytest.raises(ValueError, match="extent needs 2 values in 2D, got 3"):
        sphmoments.generate("cartesian", 2, 0.1, [1, 1, 1])
    with pytest.raises(ValueError, match="free_surface `disk:1`: expected plane:P:N"):
        sphmoments.generate("cartesian", 2, 0.1, [1, 1], free_surface=["disk:1"])
    with pytest.raises(ValueError, match="dim must be 1, 2 or 3"):
        sphmoments.kernels(4)


def test_bad_files(tmp_path):
    with pytest.raises(FileNotFoundError):
        sphmoments.read(tmp_path / "missing.csv")
    with pytest.raises(FileNotFoundError):
        sphmoments.read(tmp_path / "missing.npz")
    with pytest.raises(ValueError, match="unknown input format"):
        sphmoments.read(tmp_path / "p.txt")
    bad = tmp_path / "bad.csv"
    bad.write_text("x,y\n1,2\n3\n")
    with pytest.raises(ValueError, match=r"bad.csv:3: 1 fields, the header has 2"):
        sphmoments.read(bad)
    with pytest.raises(ValueError, match="unknown output format"):
        sphmoments.write(tmp_path / "p.txt", {"x": [1.0]})
    with pytest.raises(ValueError, match="column `y` has 2 rows, `x` has 1"):
        sphmoments.write(tmp_path / "p.csv", {"x": [1.0], "y": [1.0, 2.0]})
    with pytest.raises(ValueError, match=r"column `n`: -9007199254740993 is neither"):
        sphmoments.write(tmp_path / "p.csv", {"n": np.array([-1, -(2**53 + 1)])})
    with pytest.raises(ValueError, match=r"column `n`: 18446744073709551615 is neither"):
        sphmoments.write(tmp_path / "p.csv", {"n": np.array([2**64 - 1], dtype=np.uint64)})
    assert not (tmp_path / "p.csv").exists()
