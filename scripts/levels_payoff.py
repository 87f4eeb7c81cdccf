#!/usr/bin/env python3
"""Compare pressure probes of runs against a reference run: the payoff measures of the
resolution levels (docs/levels.md).

    scripts/levels_payoff.py REF_DIR RUN_DIR [RUN_DIR ...] --probe P1 --probe P3
        [--average 0.005] [--arrival 1000] [--window 0.25] [--span 0 2]

For each probe column p_NAME of each run's probes.csv:
  * peak: the largest value of the centred moving average over --average s (Pa) and its time
    (with --first-peak W: within W s after the arrival);
  * arrival: the first sample above --arrival Pa (s);
  * window means: the means over consecutive --window s windows of --span (Pa);
and the errors against REF_DIR's: |peak − ref|, |arrival − ref|, and the mean over the windows
of |mean − ref mean|. Plain Python (no numpy), so it runs anywhere.
"""
import argparse
import csv
import json
import os
import sys


def read(dir_):
    path = os.path.join(dir_, "probes.csv")
    with open(path) as f:
        rows = [r for r in csv.reader(l for l in f if not l.startswith("#"))]
    header, data = rows[0], rows[1:]
    cols = {name: [float(r[k]) for r in data] for k, name in enumerate(header)}
    return cols


def moving_average(t, p, width):
    half = 0.5 * width
    lo = hi = 0
    s = 0.0
    out = []
    for ti in t:
        while hi < len(t) and t[hi] <= ti + half:
            s += p[hi]
            hi += 1
        while t[lo] < ti - half:
            s -= p[lo]
            lo += 1
        out.append(s / (hi - lo))
    return out


def measures(cols, probe, args):
    t, p = cols["t"], cols["p_" + probe]
    avg = moving_average(t, p, args.average)
    arrival = next((ti for ti, pi in zip(t, p) if pi > args.arrival), None)
    span = range(len(avg))
    if args.first_peak is not None and arrival is not None:
        span = [i for i in span if arrival <= t[i] <= arrival + args.first_peak]
    k = max(span, key=lambda i: avg[i])
    a, b = args.span
    n = round((b - a) / args.window)
    means = []
    for w in range(n):
        lo, hi = a + w * args.window, a + (w + 1) * args.window
        vals = [pi for ti, pi in zip(t, p) if lo <= ti < hi]
        means.append(sum(vals) / len(vals) if vals else None)
    return {"peak": avg[k], "peak_time": t[k], "arrival": arrival, "window_means": means}


def errors(m, ref):
    pairs = [(x, y) for x, y in zip(m["window_means"], ref["window_means"]) if x is not None and y is not None]
    return {
        "peak": abs(m["peak"] - ref["peak"]),
        "arrival": None if m["arrival"] is None or ref["arrival"] is None else abs(m["arrival"] - ref["arrival"]),
        "windows": sum(abs(x - y) for x, y in pairs) / len(pairs) if pairs else None,
    }


def wall_time(dir_):
    try:
        with open(os.path.join(dir_, "summary.json")) as f:
            s = json.load(f)
        return s.get("wall_time"), s.get("particle_steps"), s.get("time")
    except OSError:
        return None, None, None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("ref")
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--probe", action="append", required=True)
    ap.add_argument("--average", type=float, default=0.005, help="moving-average width (s)")
    ap.add_argument("--arrival", type=float, default=1000.0, help="arrival threshold (Pa)")
    ap.add_argument("--window", type=float, default=0.25, help="window width (s)")
    ap.add_argument("--span", type=float, nargs=2, default=[0.0, 2.0], help="window span (s)")
    ap.add_argument("--first-peak", type=float, help="peak only within this many s after the arrival (the first peak)")
    ap.add_argument("--json", help="also write the measures and errors to this file")
    args = ap.parse_args()
    ref_cols = read(args.ref)
    out = {"reference": args.ref, "runs": {}}
    for probe in args.probe:
        ref = measures(ref_cols, probe, args)
        print(f"{probe}: reference {args.ref}: peak {ref['peak']:.1f} Pa at {ref['peak_time']:.4f} s, arrival {ref['arrival']}")
        for run in args.runs:
            m = measures(read(run), probe, args)
            e = errors(m, ref)
            wt, ps, tt = wall_time(run)
            out["runs"].setdefault(run, {})[probe] = {"measures": m, "errors": e}
            arr = "none" if e["arrival"] is None else f"{e['arrival']:.4f} s"
            win = "none" if e["windows"] is None else f"{e['windows']:.1f} Pa"
            print(f"  {run}: peak {m['peak']:.1f} Pa at {m['peak_time']:.4f} s (error {e['peak']:.1f} Pa), arrival {m['arrival']} (error {arr}), window-mean error {win}, wall {wt} s")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
