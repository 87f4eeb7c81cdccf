#!/usr/bin/env python3
"""Particle sets as CSV for the peer comparisons (numpy; scipy for `poisson`).

Header x,y[,z],volume (with --walls also kind: 0 fluid, 1 wall); numbers written with %.17g,
which round-trips every float64. Volumes are dx^d, or box volume / N for `poisson`.

Arrangements
  grid     Cartesian lattice of spacing dx from the origin
  jitter   the lattice, each coordinate moved by a uniform offset in [-amp dx, amp dx]
  poisson  random points at least rmin dx apart (dart throwing in batches) in a box that holds
           N points at mean spacing dx
  block    the lattice as a fluid block; --walls L adds L layers of wall particles below and on
           the sides (a tank open at the top, its side walls two layers higher than the fluid)
  ball     the lattice points inside a disc (2D) or ball (3D) of radius R about the origin

The lattice shape is --nx NX NY [NZ], or --n N for a near-cubic lattice of about N points.

Examples
  gen_points.py jitter --dim 2 --nx 1000 1000 --dx 0.01 --seed 2 -o j2d_1e6.csv
  gen_points.py poisson --dim 3 --n 20000 --dx 0.01 --seed 3 -o p3d.csv
  gen_points.py block --dim 2 --nx 100 50 --dx 0.01 --walls 3 -o tank.csv
"""
import argparse
import sys

import numpy as np


def lattice(shape, dx, origin=0.0):
    axes = [origin + dx * np.arange(s, dtype=float) for s in shape]
    grids = np.meshgrid(*axes, indexing="ij")
    return np.stack([g.ravel() for g in grids], axis=1)


def poisson(n, dim, dx, rmin, rng, rounds=300):
    """Points in [0, L)^dim, L = dx n^(1/dim), pairwise at least rmin apart: each round throws
    candidates, drops those near an accepted point and, of two close candidates, the later one."""
    from scipy.spatial import cKDTree

    side = dx * n ** (1.0 / dim)
    kept = np.empty((0, dim))
    for _ in range(rounds):
        need = n - len(kept)
        if need <= 0:
            break
        cand = rng.uniform(0.0, side, size=(max(2 * need, 1000), dim))
        if len(kept):
            dist, _ = cKDTree(kept).query(cand, distance_upper_bound=rmin)
            cand = cand[dist >= rmin]
        drop = np.zeros(len(cand), bool)
        if len(cand) > 1:
            close = cKDTree(cand).query_pairs(rmin, output_type="ndarray")
            if len(close):
                drop[close.max(axis=1)] = True
        kept = np.vstack([kept, cand[~drop][:need]])
    return kept, side ** dim / len(kept), side


def tank_walls(shape, dx, layers):
    """Wall layers around a fluid block of `shape` lattice points (bottom and sides)."""
    dim = len(shape)
    outer = [s + 2 * layers for s in shape]
    outer[-1] = shape[-1] + layers + 2
    pts = lattice(outer, dx, origin=-layers * dx)
    inside = np.ones(len(pts), bool)
    for k in range(dim):
        inside &= pts[:, k] > -0.5 * dx
        if k < dim - 1:
            inside &= pts[:, k] < (shape[k] - 0.5) * dx
    return pts[~inside]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("arrangement", choices=["grid", "jitter", "poisson", "block", "ball"])
    p.add_argument("--dim", type=int, choices=(2, 3), default=2)
    p.add_argument("--n", type=int, default=1000, help="about this many points (default 1000)")
    p.add_argument("--nx", type=int, nargs="+", help="lattice shape, one count per axis")
    p.add_argument("--dx", type=float, default=1.0, help="spacing (poisson: mean spacing)")
    p.add_argument("--amp", type=float, default=0.1, help="jitter amplitude / dx (default 0.1)")
    p.add_argument("--rmin", type=float, default=0.7, help="poisson minimum distance / dx (default 0.7)")
    p.add_argument("--radius", type=float, help="ball radius (default: about N points)")
    p.add_argument("--walls", type=int, default=0, help="block: wall layers (default 0)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("-o", "--out", default="-")
    a = p.parse_args(argv)
    d, dx = a.dim, a.dx
    rng = np.random.default_rng(a.seed)
    shape = a.nx or [max(1, round(a.n ** (1.0 / d)))] * d
    if len(shape) != d:
        p.error(f"--nx needs {d} counts")
    kind = None
    vol = dx ** d
    if a.arrangement in ("grid", "jitter", "block"):
        pts = lattice(shape, dx)
        if a.arrangement == "jitter":
            pts += rng.uniform(-a.amp * dx, a.amp * dx, size=pts.shape)
        if a.arrangement == "block" and a.walls > 0:
            walls = tank_walls(shape, dx, a.walls)
            kind = np.r_[np.zeros(len(pts), int), np.ones(len(walls), int)]
            pts = np.vstack([pts, walls])
    elif a.arrangement == "poisson":
        pts, vol, side = poisson(a.n, d, dx, a.rmin * dx, rng)
        print(f"poisson: box side {side:.17g}, minimum distance {a.rmin * dx:.17g}", file=sys.stderr)
    else:
        unit_ball = np.pi if d == 2 else 4.0 * np.pi / 3.0
        radius = a.radius or dx * (a.n / unit_ball) ** (1.0 / d)
        m = int(np.ceil(radius / dx)) + 1
        pts = lattice([2 * m + 1] * d, dx, origin=-m * dx)
        pts = pts[np.einsum("pk,pk->p", pts, pts) < radius * radius]

    n = len(pts)
    names = list("xyz"[:d]) + ["volume"]
    data = [pts, np.full((n, 1), vol)]
    fmt = ["%.17g"] * (d + 1)
    if kind is not None:
        names.append("kind")
        data.append(kind[:, None])
        fmt.append("%d")
    with (sys.stdout if a.out == "-" else open(a.out, "w")) as out:
        out.write(",".join(names) + "\n")
        np.savetxt(out, np.hstack(data), fmt=fmt, delimiter=",")
    print(f"{a.arrangement}: {n} points, {d}D, dx {dx:g}, volume {vol:.6g}", file=sys.stderr)


if __name__ == "__main__":
    main()
