"""Input conversions (float32, lists, non-contiguous arrays) and thread counts."""

from __future__ import annotations

import numpy as np
import sphmoments

rng = np.random.default_rng(3)
POS = (np.array([[i, j] for i in range(30) for j in range(30)], dtype=np.float64)
       + rng.uniform(-0.2, 0.2, (900, 2))) * 0.01
VOL = np.full(900, 1e-4)
H = 0.031


def same(a: dict, b: dict) -> bool:
    return list(a) == list(b) and all(np.array_equal(a[k], b[k]) for k in a)


def test_float32_and_lists_are_converted():
    p32 = POS.astype(np.float32)
    v32 = VOL.astype(np.float32)
    ref = sphmoments.moments(p32.astype(np.float64), v32.astype(np.float64), H)
    assert same(sphmoments.moments(p32, v32, H), ref)
    assert same(sphmoments.moments(p32.tolist(), v32.tolist(), H), ref)
    assert same(sphmoments.moments(POS.tolist(), VOL.tolist(), H),
                sphmoments.moments(POS, VOL, H))
    assert same(sphmoments.moments(p32, 1e-4, np.float32(H).item()), sphmoments.moments(
        p32.astype(np.float64), 1e-4, float(np.float32(H))))
    assert same(sphmoments.moments(POS, VOL, np.full(900, H)), sphmoments.moments(POS, VOL, H))


def test_non_contiguous_input_is_copied():
    wide = np.zeros((900, 4))
    wide[:, ::2] = POS
    strided = wide[:, ::2]
    assert not strided.flags.c_contiguous
    ref = sphmoments.moments(POS, VOL, H)
    assert same(sphmoments.moments(strided, VOL, H), ref)
    assert same(sphmoments.moments(np.asfortranarray(POS), VOL, H), ref)
    assert same(sphmoments.moments(POS[::-1][::-1], np.zeros(1800)[::2] + 1e-4, H), ref)


def test_threads_give_identical_results():
    one = sphmoments.classify(POS, VOL, H, threads=1, surface_method="both")
    two = sphmoments.classify(POS, VOL, H, threads=2, surface_method="both")
    default = sphmoments.classify(POS, VOL, H, surface_method="both")
    assert same(one, two) and same(one, default)
    assert same(sphmoments.moments(POS, VOL, H, cheap=True, threads=1),
                sphmoments.moments(POS, VOL, H, cheap=True, threads=2))


def test_result_types():
    r = sphmoments.moments(POS, VOL, H, cheap=True)
    assert r["id"].dtype == np.uint32 and r["n_h"].dtype == np.uint32
    assert r["det_err"].dtype == np.float64 and r["matrix"].shape == (900, 3, 3)
    assert list(r)[:8] == ["id", "x", "y", "n_h", "sum_r", "det_err", "lambda_min", "m00"]
    assert list(r)[-2:] == ["det_err_con", "matrix"]
    k = sphmoments.kernels(3)
    assert len(k["kernel"]) == 7 and k["c_k"].shape == (7,)
    assert sphmoments.__version__


def test_the_gil_is_released_during_the_computation():
    import threading
    import time

    n = 400
    pos = np.array([[i, j] for i in range(n) for j in range(n)], dtype=np.float64) * 0.01
    stamps, done = [], threading.Event()

    def work():
        t0 = time.perf_counter()
        sphmoments.moments(pos, 1e-4, 0.031, cheap=True, threads=1)
        stamps.append(time.perf_counter() - t0)
        done.set()

    worker = threading.Thread(target=work)
    ticks = []
    worker.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    worker.join()
    gaps = np.diff(ticks)
    # With the GIL held the main thread would stall for the whole call (at most a tick before
    # it). Released, it ticks every ~1 ms while the moments are computed; building the result
    # arrays at the end holds the GIL again, legitimately, so only a share of the call is
    # required to be covered by short gaps.
    ticking = gaps[gaps < 0.01].sum()
    assert len(ticks) > 10 and ticking > 0.25 * stamps[0], (ticking, stamps[0], gaps.max())


def test_a_one_element_array_is_per_particle():
    r = sphmoments.moments([[0.0, 0.0]], np.array([0.5]), np.array([1.0]))
    assert r["m00"][0] == 0.5 * 7.0 / np.pi
