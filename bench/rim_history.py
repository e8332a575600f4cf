#!/usr/bin/env python3
"""R_rim as the crater forms, over ensembles of runs: reads crater_history.csv of each run folder
given, applies the automatic end's rule (bench/end_rules.py, as engine/measure/crater_history.hpp)
to each history, and prints, per ensemble, R_rim where that rule would have stopped the run and the mean R_rim in time
windows (each run's mean over its checks in the window, then mean +- standard error over runs).

Usage: bench/rim_history.py --h 0.005 LABEL=GLOB [LABEL=GLOB ...]
       e.g. rz='/tmp/runs/rz_*' 3d='/tmp/runs/3d_*'   (the runs without run.auto_end, to 0.3 s)
Standard library only.
"""
import argparse
import glob
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import end_rules  # noqa: E402

WINDOWS_MS = [(50, 80), (80, 110), (110, 150), (150, 200), (200, 250), (250, 300), (150, 300)]


def tuples(history):
    """(t, R_rim, d_c, bed kinetic fraction) per check of one end_rules.load history."""
    return [(h["t_s"], h["rim_radius_m"], h["depth_m"], h["bed_kinetic_fraction"]) for h in history]


def mean_se(values):
    m = statistics.fmean(values)
    se = statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else 0.0
    return m, se


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--h", type=float, help="smoothing length of the runs [m] (unused: the rule is in fractions of the crater)")
    ap.add_argument("ensembles", nargs="+", help="LABEL=GLOB of run folders")
    a = ap.parse_args()
    ens, raw = {}, {}
    for spec in a.ensembles:
        label, pattern = spec.split("=", 1)
        folders = sorted(f for f in glob.glob(pattern) if os.path.exists(f + "/result.json"))  # finished runs
        if not folders:
            raise SystemExit(f"rim_history: no run folder matches {pattern}")
        raw[label] = [end_rules.load(f) for f in folders]
        ens[label] = [tuples(x) for x in raw[label]]
    print("At the automatic end's stop (rule applied to each history):")
    for label, hs in ens.items():
        stops = [end_rules.automatic_end(x) for x in raw[label]]
        rr = [100 * x[i][1] for x, i in zip(hs, stops)]
        tt = [1000 * x[i][0] for x, i in zip(hs, stops)]
        m, se = mean_se(rr)
        sd = statistics.stdev(rr) if len(rr) > 1 else 0.0
        print(f"  {label}: {len(hs)} runs, stop at {statistics.fmean(tt):.0f} ms ({min(tt):.0f}-{max(tt):.0f}),"
              f" R_rim {m:.2f} +- {se:.2f} cm (sd {sd:.2f})")
    print("Mean R_rim [cm] in time windows:")
    print("  window     " + "".join(f"{label:>22}" for label in ens) + ("   ratio" if len(ens) == 2 else ""))
    for lo, hi in WINDOWS_MS:
        cells, means = [], []
        for hs in ens.values():
            per = []
            for x in hs:
                vals = [100 * r for t, r, _, _ in x if lo <= 1000 * t < hi + 1e-6]
                if vals:
                    per.append(statistics.fmean(vals))
            m, se = mean_se(per) if per else (float("nan"), 0.0)
            means.append((m, se))
            cells.append(f"{m:.2f} +- {se:.2f} (n={len(per)})")
        line = f"  {lo:3d}-{hi:3d} ms " + "".join(f"{c:>22}" for c in cells)
        if len(means) == 2:
            (m1, s1), (m2, s2) = means
            q = m1 / m2 - 1.0
            dq = (m1 / m2) * math.hypot(s1 / m1, s2 / m2)
            line += f"   {100 * q:+.1f} +- {100 * dq:.1f}%"
        print(line)


if __name__ == "__main__":
    main()
