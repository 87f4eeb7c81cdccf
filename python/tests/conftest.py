"""Shared helpers: the command-line binary, running it, reading its CSV output exactly."""

from __future__ import annotations

import csv
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]


def binary() -> Path:
    """The release binary (SPHMOMENTS_BIN overrides target/release/sphmoments)."""
    return Path(os.environ.get("SPHMOMENTS_BIN", ROOT / "target" / "release" / "sphmoments"))


@pytest.fixture(scope="session")
def cli():
    """Run `sphmoments ARGS...`, failing the test on a non-zero exit."""
    exe = binary()
    if not exe.exists():
        message = f"{exe} is missing: run `cargo build --release` first"
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)

    def run(*args: object) -> subprocess.CompletedProcess:
        p = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
        return p

    return run


def read_csv(path: Path) -> dict[str, np.ndarray]:
    """A CSV as float64 columns parsed with Python's float() (exact for shortest round-trip
    output), text columns as str arrays."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names, body = rows[0], rows[1:]
    out = {}
    for k, name in enumerate(names):
        cells = [r[k] for r in body]
        try:
            out[name] = np.array([float(c) for c in cells], dtype=np.float64)
        except ValueError:
            out[name] = np.array(cells)
    return out


def assert_columns_equal(result: dict, expected: dict, names=None) -> None:
    """Every named column of `result` equals `expected` exactly (NaN equal to NaN)."""
    names = [n for n in result if n != "matrix"] if names is None else names
    assert names, "no columns compared"
    for name in names:
        a = np.asarray(result[name], dtype=np.float64)
        b = np.asarray(expected[name], dtype=np.float64)
        assert a.shape == b.shape, name
        assert np.array_equal(a, b, equal_nan=True), (
            f"column {name}: {np.count_nonzero(a != b)} of {a.size} differ"
        )


def positions_of(columns: dict, dim: int) -> np.ndarray:
    """The (N, dim) positions of x, y[, z] columns."""
    return np.column_stack([columns[a] for a in "xyz"[:dim]])
