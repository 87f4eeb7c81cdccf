#!/usr/bin/env python3
"""An independent numpy + scipy implementation of the moments matrix, for comparison.

Same conventions and columns as `sphmoments moments` (docs/conventions.md): support radius h,
r_ab = r_a - r_b, V_b = volume, sums over every b with |r_ab| < h including b = a,

    M[0][0]     =  sum_b V_b W_ab           M[0][1+j]   = -sum_b V_b r_ab^j W_ab
    M[1+i][0]   =  sum_b V_b d_i W_ab       M[1+i][1+j] = -sum_b V_b r_ab^j d_i W_ab

det_err = |det M - 1|, sum_r = |sum_{b != a} r_ab|, n_h = #{b != a}, lambda_min = smallest
eigenvalue of the lower-right d x d block; with --cheap also det_err_con of
M_con = sum_b V_b W_ab [[1, -r^T], [-c r, c r r^T]], c = c_K / h^2.

The neighbour pairs come from scipy's cKDTree, the sums from numpy.bincount over the pairs, so
nothing is shared with the Rust code but the formulas.

Usage
  moments_ref.py IN.csv --dim 2 --kernel wendland-c2 --h 0.03 [--volume V] [--cheap]
                 [-o OUT.csv | -o none] [--threads T] [--timing] [--compare SPHMOMENTS.csv]
  moments_ref.py --selftest

IN.csv: a header with x,y[,z] and optionally volume; other columns are ignored. --compare
reads a `sphmoments moments` CSV of the same input and prints the largest difference of every
column (exit code 1 when one exceeds 1e-9 relative to the column's largest magnitude).
"""
import argparse
import math
import sys
import time

import numpy as np
from scipy.spatial import cKDTree

A_GAUSS = 9.0


def _pos(x):
    return np.maximum(x, 0.0)


# f(z) and f'(z) on 0 <= z < 1 (support radius 1)
SHAPES = {
    "wendland-c2": lambda z: ((1 - z) ** 4 * (1 + 4 * z), -20 * z * (1 - z) ** 3),
    "wendland-c4": lambda z: ((1 - z) ** 6 * (1 + 6 * z + 35 / 3 * z * z),
                              -56 / 3 * z * (1 + 5 * z) * (1 - z) ** 5),
    "wendland-c6": lambda z: ((1 - z) ** 8 * (1 + 8 * z + 25 * z * z + 32 * z ** 3),
                              -22 * z * (1 + 7 * z + 16 * z * z) * (1 - z) ** 7),
    "poly6": lambda z: ((1 - z * z) ** 3, -6 * z * (1 - z * z) ** 2),
    "cubic-spline": lambda z: (np.where(z <= 0.5, 1 - 6 * z * z + 6 * z ** 3, 2 * (1 - z) ** 3),
                               np.where(z <= 0.5, 18 * z * z - 12 * z, -6 * (1 - z) ** 2)),
    "quintic-spline": lambda z: (
        (1 - z) ** 5 - 6 * _pos(2 / 3 - z) ** 5 + 15 * _pos(1 / 3 - z) ** 5,
        -5 * ((1 - z) ** 4 - 6 * _pos(2 / 3 - z) ** 4 + 15 * _pos(1 / 3 - z) ** 4)),
    "gaussian": lambda z: (np.exp(-A_GAUSS * z * z), -2 * A_GAUSS * z * np.exp(-A_GAUSS * z * z)),
}
BREAKS = {"cubic-spline": [0.5], "quintic-spline": [1 / 3, 2 / 3]}
SPHERE = {1: 2.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}


def _radial(name, power):
    """int_0^1 f(z) z^power dz by Gauss-Legendre per polynomial piece (exact for the
    polynomial kernels, to rounding for the Gaussian with 60 nodes)."""
    x, w = np.polynomial.legendre.leggauss(60)
    edges = [0.0] + BREAKS.get(name, []) + [1.0]
    total = 0.0
    for lo, hi in zip(edges[:-1], edges[1:]):
        z = 0.5 * (hi - lo) * x + 0.5 * (hi + lo)
        total += 0.5 * (hi - lo) * np.sum(w * SHAPES[name](z)[0] * z ** power)
    return total


def alpha(name, dim):
    """alpha_d with int W dV = 1 over the support ball, by quadrature (not a table)."""
    return 1.0 / (SPHERE[dim] * _radial(name, dim - 1))


def c_k(name, dim):
    """c_K = d / mu2, mu2 = (1/h^2) int r^2 W dV."""
    return dim / (alpha(name, dim) * SPHERE[dim] * _radial(name, dim + 1))


def kernel(name, r, h, dim):
    """W(r) and dW/dr for an array of distances (zero for r >= h)."""
    z = np.minimum(np.asarray(r, dtype=float) / h, 1.0)
    f, fp = SHAPES[name](z)
    inside = z < 1.0
    a = alpha(name, dim)
    return (np.where(inside, a / h ** dim * f, 0.0),
            np.where(inside, a / h ** (dim + 1) * fp, 0.0))


def moments(pts, vol, h, name, cheap=False, threads=1, timing=None):
    """Dict of n_h, sum_r, det_err, lambda_min, M (N, d+1, d+1) and det_err_con (with cheap)."""
    t = timing if timing is not None else {}
    t0 = time.perf_counter()
    n, d = pts.shape
    vol = np.broadcast_to(np.asarray(vol, dtype=float), (n,))
    pairs = cKDTree(pts).query_pairs(h, output_type="ndarray")  # |r| <= h, i < j
    t["neighbours"] = time.perf_counter() - t0
    c = c_k(name, d) / h ** 2
    keys = ["w"] + [f"w{k}" for k in range(d)] + [f"g{k}" for k in range(d)]
    keys += [f"g{k}{l}" for k in range(d) for l in range(d)] + [f"r{k}" for k in range(d)]
    keys += [f"w{k}{l}" for k in range(d) for l in range(d)] + ["n"]

    def part(lo, hi):
        i, j = pairs[lo:hi, 0], pairs[lo:hi, 1]
        r = pts[i] - pts[j]
        dist = np.sqrt(np.einsum("pk,pk->p", r, r))
        keep = dist < h
        i, j, r, dist = i[keep], j[keep], r[keep], dist[keep]
        w, dw = kernel(name, dist, h, d)
        s = np.divide(dw, dist, out=np.zeros_like(dw), where=dist > 0)
        out = {}

        def add(key, term, odd):
            # a gets V_b term(r_ab), b gets V_a term(r_ba) = V_a (-1)^odd term(r_ab)
            sign = -1.0 if odd else 1.0
            out[key] = (np.bincount(i, vol[j] * term, minlength=n)
                        + sign * np.bincount(j, vol[i] * term, minlength=n))

        add("w", w, False)
        for k in range(d):
            add(f"w{k}", -r[:, k] * w, True)
            add(f"g{k}", s * r[:, k], True)
            out[f"r{k}"] = np.bincount(i, r[:, k], minlength=n) - np.bincount(j, r[:, k], minlength=n)
            for l in range(d):
                add(f"g{k}{l}", -s * r[:, k] * r[:, l], False)
                add(f"w{k}{l}", w * r[:, k] * r[:, l], False)
        out["n"] = np.bincount(i, minlength=n) + np.bincount(j, minlength=n)
        return out

    t1 = time.perf_counter()
    # pieces of at most CHUNK pairs bound the temporaries; `threads` pieces at a time
    chunk = 1 << 21
    starts = list(range(0, len(pairs), chunk)) or [0]
    acc = {key: np.zeros(n) for key in keys}
    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(max(threads, 1)) as ex:
        for k in range(0, len(starts), max(threads, 1)):
            batch = starts[k:k + max(threads, 1)]
            for out in ex.map(lambda lo: part(lo, min(lo + chunk, len(pairs))), batch):
                for key in keys:
                    acc[key] += out[key]
    w0 = kernel(name, 0.0, h, d)[0]
    m = np.zeros((n, d + 1, d + 1))
    m[:, 0, 0] = acc["w"] + vol * w0
    for k in range(d):
        m[:, 0, 1 + k] = acc[f"w{k}"]
        m[:, 1 + k, 0] = acc[f"g{k}"]
        for l in range(d):
            m[:, 1 + k, 1 + l] = acc[f"g{k}{l}"]
    res = {
        "n_h": acc["n"].astype(np.int64),
        "sum_r": np.sqrt(sum(acc[f"r{k}"] ** 2 for k in range(d))),
        "det_err": np.abs(np.linalg.det(m) - 1.0),
        "lambda_min": np.linalg.eigvalsh(m[:, 1:, 1:])[:, 0],
        "M": m,
    }
    if cheap:
        mc = np.zeros_like(m)
        mc[:, 0, 0] = m[:, 0, 0]
        for k in range(d):
            mc[:, 0, 1 + k] = acc[f"w{k}"]
            mc[:, 1 + k, 0] = c * acc[f"w{k}"]
            for l in range(d):
                mc[:, 1 + k, 1 + l] = c * acc[f"w{k}{l}"]
        res["det_err_con"] = np.abs(np.linalg.det(mc) - 1.0)
    t["moments"] = time.perf_counter() - t1
    return res


def columns(res, pts):
    """The output columns in sphmoments' order."""
    n, d = pts.shape
    cols = {"id": np.arange(n)}
    for k, axis in enumerate("xyz"[:d]):
        cols[axis] = pts[:, k]
    for key in ("n_h", "sum_r", "det_err", "lambda_min"):
        cols[key] = res[key]
    for i in range(d + 1):
        for j in range(d + 1):
            cols[f"m{i}{j}"] = res["M"][:, i, j]
    if "det_err_con" in res:
        cols["det_err_con"] = res["det_err_con"]
    return cols


def read_csv(path, dim):
    with open(path) as fh:
        header = [c.strip() for c in fh.readline().split(",")]
    names = list("xyz"[:dim]) + (["volume"] if "volume" in header else [])
    missing = [c for c in names if c not in header]
    if missing:
        raise SystemExit(f"{path}: no column {missing[0]!r} (header: {','.join(header)})")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2,
                      usecols=[header.index(c) for c in names])
    return np.ascontiguousarray(data[:, :dim]), (data[:, dim] if "volume" in names else None)


def write_csv(path, cols):
    names = list(cols)
    ints = {"id", "n_h"}
    fmt = ",".join("%d" if c in ints else "%.17g" for c in names)
    data = np.column_stack([cols[c] for c in names])
    with (sys.stdout if path == "-" else open(path, "w")) as out:
        out.write(",".join(names) + "\n")
        np.savetxt(out, data, fmt=fmt, delimiter=",")


def compare(cols, path):
    """Largest difference of each column against a sphmoments output; 0 when all agree."""
    with open(path) as fh:
        header = [c.strip() for c in fh.readline().split(",")]
    theirs = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2,
                        usecols=[header.index(c) for c in cols if c in header])
    worst = 0.0
    for k, name in enumerate(c for c in cols if c in header):
        ours = np.asarray(cols[name], dtype=float)
        scale = max(np.max(np.abs(ours)), 1e-300)
        rel = np.max(np.abs(theirs[:, k] - ours)) / scale
        worst = max(worst, rel)
        print(f"{name:12s} max |difference| / max |value| = {rel:.3e}")
    return 0 if worst <= 1e-9 else 1


def selftest():
    """Normalisation, c_K, derivatives, lattice identity, symmetry and brute force."""
    ok = True

    def check(label, err, tol):
        nonlocal ok
        good = abs(err) <= tol
        ok &= good
        print(f"  {'ok  ' if good else 'FAIL'} {label}: {err:.2e} (tolerance {tol:.0e})")

    rng = np.random.default_rng(1)
    exact_ck = {"wendland-c2": (14, 72 / 5, 15), "wendland-c4": (55 / 3, 132 / 7, 39 / 2),
                "wendland-c6": (91 / 4, 70 / 3, 24), "poly6": (9, 10, 11),
                "cubic-spline": (12, 392 / 31, 40 / 3),
                "quintic-spline": (18, 51624 / 2771, 135 / 7)}
    closed = {"wendland-c2": (7 / math.pi, 21 / (2 * math.pi)),
              "wendland-c4": (9 / math.pi, 495 / (32 * math.pi)),
              "poly6": (4 / math.pi, 315 / (64 * math.pi)),
              "cubic-spline": (40 / (7 * math.pi), 8 / math.pi)}
    for name in SHAPES:
        for d in (1, 2, 3):
            if name in exact_ck:
                check(f"{name} {d}D c_K against its fraction", c_k(name, d) / exact_ck[name][d - 1] - 1, 1e-13)
        if name in closed:
            for d in (2, 3):
                check(f"{name} {d}D alpha against its closed form", alpha(name, d) / closed[name][d - 2] - 1, 1e-13)
        r = np.linspace(0.013, 0.987, 300)
        e = 1e-6
        w_plus, w_minus = kernel(name, r + e, 1.0, 2)[0], kernel(name, r - e, 1.0, 2)[0]
        dw = kernel(name, r, 1.0, 2)[1]
        check(f"{name} dW/dr against central differences", np.max(np.abs((w_plus - w_minus) / (2 * e) - dw)) / np.max(np.abs(dw)), 1e-7)
    for d in (2, 3):
        dx = 0.1
        axis = dx * np.arange(-7, 8)
        pts = np.stack([g.ravel() for g in np.meshgrid(*([axis] * d), indexing="ij")], axis=1)
        centre = int(np.argmin(np.einsum("pk,pk->p", pts, pts)))
        for name in SHAPES:
            res = moments(pts, dx ** d, 3 * dx, name)
            mc = res["M"][centre]
            odd = max(np.max(np.abs(mc[0, 1:])), np.max(np.abs(mc[1:, 0])), res["sum_r"][centre])
            check(f"{name} {d}D lattice centre: odd entries and sum_r vanish", odd, 1e-12)
            check(f"{name} {d}D lattice centre, h = 3 dx: max |M - I|", np.max(np.abs(mc - np.eye(d + 1))), 0.05)
        pts = rng.uniform(0, 1, (250, d))
        vol = rng.uniform(0.5, 1.5, 250) / 250
        h = 0.3
        diff = pts[:, None, :] - pts[None, :, :]
        dist = np.linalg.norm(diff, axis=2)
        for name in SHAPES:
            res = moments(pts, vol, h, name, cheap=True, threads=3)
            w, dw = kernel(name, dist, h, d)
            s = np.divide(dw, dist, out=np.zeros_like(dw), where=dist > 0)
            m = np.zeros((250, d + 1, d + 1))
            m[:, 0, 0] = w @ vol
            m[:, 0, 1:] = -np.einsum("ab,abk->ak", w * vol, diff)
            m[:, 1:, 0] = np.einsum("ab,abk->ak", s * vol, diff)
            m[:, 1:, 1:] = -np.einsum("ab,abk,abl->akl", s * vol, diff, diff)
            check(f"{name} {d}D brute force O(N^2) against the tree", np.max(np.abs(m - res["M"])) / np.max(np.abs(m)), 1e-12)
            inside = (dist < h) & (dist > 0)
            check(f"{name} {d}D n_h brute force", np.max(np.abs(inside.sum(1) - res["n_h"])), 0)
            mc = np.zeros_like(m)
            c = c_k(name, d) / h ** 2
            mc[:, 0, 0] = m[:, 0, 0]
            mc[:, 0, 1:] = m[:, 0, 1:]
            mc[:, 1:, 0] = c * m[:, 0, 1:]
            mc[:, 1:, 1:] = c * np.einsum("ab,abk,abl->akl", w * vol, diff, diff)
            check(f"{name} {d}D det_err_con brute force", np.max(np.abs(np.abs(np.linalg.det(mc) - 1) - res["det_err_con"])), 1e-10)
    print("selftest", "passed" if ok else "FAILED")
    return 0 if ok else 1


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("input", nargs="?")
    p.add_argument("--dim", type=int, choices=(2, 3), default=2)
    p.add_argument("--kernel", choices=sorted(SHAPES), default="wendland-c2")
    p.add_argument("--h", type=float, help="support radius")
    p.add_argument("--volume", type=float, help="volume of every particle when the CSV has none")
    p.add_argument("--cheap", action="store_true", help="also det_err_con")
    p.add_argument("-o", "--out", default="-", help="output CSV, '-' stdout, 'none' no output")
    p.add_argument("--threads", type=int, default=1, help="threads for the pair sums")
    p.add_argument("--timing", action="store_true", help="phase times on stderr")
    p.add_argument("--compare", metavar="CSV", help="a sphmoments moments output to compare with")
    p.add_argument("--selftest", action="store_true")
    a = p.parse_args(argv)
    if a.selftest:
        return selftest()
    if a.input is None or a.h is None:
        p.error("IN.csv and --h are required")
    times = {}
    t0 = time.perf_counter()
    pts, vol = read_csv(a.input, a.dim)
    if vol is None:
        if a.volume is None:
            p.error(f"{a.input} has no volume column: give --volume")
        vol = a.volume
    times["read"] = time.perf_counter() - t0
    res = moments(pts, vol, a.h, a.kernel, a.cheap, a.threads, times)
    cols = columns(res, pts)
    t1 = time.perf_counter()
    if a.out != "none":
        write_csv(a.out, cols)
    times["write"] = time.perf_counter() - t1
    times["total"] = time.perf_counter() - t0
    if a.timing:
        print(" ".join(f"{k} {v:.3f} s" for k, v in times.items()), f"({len(pts)} particles)", file=sys.stderr)
    return compare(cols, a.compare) if a.compare else 0


if __name__ == "__main__":
    sys.exit(main())
