"""Three particles computed by hand in NumPy from the kernel formula (docs/conventions.md § 1, § 5)."""

from __future__ import annotations

import numpy as np
import pytest
import sphmoments

# Wendland C2 with support radius h: W = alpha_d / h^d (1 - q)^4 (1 + 4q), q = r/h < 1,
# alpha_2 = 7/pi; dW/dr = alpha_d / h^(d+1) f'(q), f'(q) = -20 q (1 - q)^3.
ALPHA_2 = 7.0 / np.pi


def w_and_dwdr(r: float, h: float) -> tuple[float, float]:
    q = r / h
    if q >= 1.0:
        return 0.0, 0.0
    return (ALPHA_2 / h**2 * (1 - q) ** 4 * (1 + 4 * q),
            ALPHA_2 / h**3 * (-20.0 * q * (1 - q) ** 3))


POS = np.array([[0.0, 0.0], [0.3, 0.05], [-0.1, 0.4]])
VOL = np.array([0.11, 0.07, 0.13])
H = 0.75


def by_hand(cheap_c: float | None = None):
    n, d = len(POS), 2
    m = np.zeros((n, d + 1, d + 1))
    mc = np.zeros((n, d + 1, d + 1))
    for a in range(n):
        for b in range(n):
            rab = POS[a] - POS[b]
            r = np.linalg.norm(rab)
            w, dw = w_and_dwdr(r, H)
            if r >= H:
                continue
            grad = dw * rab / r if r > 0 else np.zeros(d)
            v = VOL[b]
            m[a, 0, 0] += v * w
            m[a, 0, 1:] += -v * rab * w
            m[a, 1:, 0] += v * grad
            m[a, 1:, 1:] += -v * np.outer(grad, rab)
            if cheap_c is not None:
                mc[a] += v * w * np.block([[np.ones((1, 1)), -rab[None, :]],
                                           [-cheap_c * rab[:, None],
                                            cheap_c * np.outer(rab, rab)]])
    return m, mc


def test_three_particles_by_hand():
    table = sphmoments.kernels(2)
    c_k = table["c_k"][table["kernel"].index("wendland-c2")]
    assert abs(table["alpha"][table["kernel"].index("wendland-c2")] - ALPHA_2) < 1e-14
    m, mc = by_hand(c_k / H**2)
    r = sphmoments.moments(POS, VOL, H, cheap=True)
    assert np.max(np.abs(r["matrix"] - m)) < 1e-14 * np.max(np.abs(m))
    assert np.allclose(r["det_err"], np.abs(np.linalg.det(m) - 1), rtol=1e-13, atol=0)
    assert np.allclose(r["det_err_con"], np.abs(np.linalg.det(mc) - 1), rtol=1e-13, atol=0)
    lam = [np.linalg.eigvalsh(0.5 * (x[1:, 1:] + x[1:, 1:].T)).min() for x in m]
    assert np.allclose(r["lambda_min"], lam, rtol=1e-13, atol=1e-15)
    assert list(r["n_h"]) == [2, 2, 2]
    sums = [np.linalg.norm(sum(POS[a] - POS[b] for b in range(3) if b != a)) for a in range(3)]
    assert np.allclose(r["sum_r"], sums, rtol=1e-14, atol=0)
    assert list(r["id"]) == [0, 1, 2]
    assert np.array_equal(r["x"], POS[:, 0]) and np.array_equal(r["y"], POS[:, 1])


def test_isolated_particle_has_only_its_self_term():
    with pytest.warns(UserWarning, match="far from the identity"):
        r = sphmoments.moments([[0.0, 0.0], [5.0, 5.0]], 0.5, 1.0)
    assert r["n_h"][0] == 0 and r["det_err"][0] == 1.0
    assert abs(r["m00"][0] - 0.5 * ALPHA_2) < 1e-15
