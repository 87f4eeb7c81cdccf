"""read() of a CSV: each column int64 when every cell is an integer literal, float64 when every
cell is a number, else str, against an independent reading with Python's csv module."""

from __future__ import annotations

import csv
import math
import re

import numpy as np
import pytest
import sphmoments

INT = re.compile(r"[+-]?[0-9]+")


def expected(path) -> dict:
    """The columns by Python's own rules: int() of integer literals in the int64 range, float()
    of numbers, else the text (fields trimmed; blank and # lines skipped)."""
    with open(path, newline="") as f:
        lines = [ln.strip() for ln in f.read().split("\n")]
    rows = [r for r in csv.reader(ln for ln in lines if ln and not ln.startswith("#"))]
    names, body = [c.strip() for c in rows[0]], [[c.strip() for c in r] for r in rows[1:]]
    out = {}
    for k, name in enumerate(names):
        cells = [r[k] for r in body]
        if cells and all(INT.fullmatch(c) and -2**63 <= int(c) < 2**63 for c in cells):
            out[name] = np.array([int(c) for c in cells], dtype=np.int64)
            continue
        try:
            out[name] = np.array([float(c) for c in cells], dtype=np.float64)
        except ValueError:
            out[name] = np.array(cells, dtype=str)
    return out


def test_columns_equal_an_independent_reading(tmp_path):
    rng = np.random.default_rng(4)
    n = 200
    ints = rng.integers(-10**6, 10**6, n)
    cols = {
        "id": [str(i) for i in range(n)],
        "signed": [f"{'+' if i > 0 else ''}{i:03d}" for i in ints],      # +12, -007, 000
        "x": [repr(float(v)) for v in rng.uniform(-1, 1, n)],
        "int_then_float": [str(i) for i in ints[:-1]] + ["0.5"],
        "float_then_int": ["2.5"] + [str(i) for i in ints[1:]],
        "int_then_text": [str(i) for i in ints[:-1]] + ["wall"],
        "neg_zero": ["-0"] * (n - 1) + ["1.5"],                         # -0.0, not 0.0
        "big": ["9223372036854775807"] * (n - 1) + ["-9223372036854775808"],
        "beyond_i64": ["9223372036854775808"] + ["1"] * (n - 1),        # a float column
        "exp": ["1e3"] + ["2"] * (n - 1),
        "empty_cell": [""] + ["1"] * (n - 1),
        "words": ["water"] * n,
    }
    text = ",".join(f" {c} " for c in cols) + "\r\n# a comment\n\n"
    for k in range(n):
        text += ",".join(cols[c][k] for c in cols) + ("\r\n" if k % 2 else "\n")
    path = tmp_path / "t.csv"
    path.write_text(text)
    got, want = sphmoments.read(path), expected(path)
    assert list(got) == list(want) == list(cols)
    kinds = {"id": "i", "signed": "i", "x": "f", "int_then_float": "f", "float_then_int": "f",
             "int_then_text": "U", "neg_zero": "f", "big": "i", "beyond_i64": "f", "exp": "f",
             "empty_cell": "U", "words": "U"}
    for name, kind in kinds.items():
        assert got[name].dtype.kind == kind, name
        assert got[name].dtype == want[name].dtype, name
        assert np.array_equal(got[name], want[name]), name
    assert all(math.copysign(1, v) == -1 for v in got["neg_zero"][:-1])
    assert got["big"][0] == 2**63 - 1 and got["big"][-1] == -2**63


def test_a_header_only_file_gives_empty_float_columns(tmp_path):
    path = tmp_path / "h.csv"
    path.write_text("a,b\n")
    got = sphmoments.read(path)
    assert list(got) == ["a", "b"] and all(v.dtype == np.float64 and v.size == 0
                                           for v in got.values())


@pytest.mark.parametrize("content,message", [
    (b"a,b\n1,2\n3\n", r"bad.csv:3: 1 fields, the header has 2"),
    (b"a,,b\n1,2,3\n", r"bad.csv:1: header field 2 is empty"),
    (b"a,b,a\n1,2,3\n", r"bad.csv:1: duplicate column `a`"),
    (b"a,b\n1,2\n\xff,3\n", r"bad.csv:3: .*UTF-8"),
    (b"\n# only a comment\n", r"bad.csv.*empty"),
])
def test_bad_files(tmp_path, content, message):
    path = tmp_path / "bad.csv"
    path.write_bytes(content)
    with pytest.raises(ValueError, match=message):
        sphmoments.read(path)


def test_a_directory_named_csv(tmp_path):
    (tmp_path / "d.csv").mkdir()
    with pytest.raises(ValueError, match="is a directory"):
        sphmoments.read(tmp_path / "d.csv")
