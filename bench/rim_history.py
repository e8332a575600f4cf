#!/usr/bin/env python3
"""R_rim as the crater forms, over ensembles of runs: reads crater_history.csv of each run folder
given, applies the automatic end's rule (simulation.hpp: R_rim and d_c within h/2 of the start
of a window of 10 checks, target kinetic energy < 5% of the impact energy) to each history, and
prints, per ensemble, R_rim where that rule would have stopped the run and the mean R_rim in time
windows (each run's mean over its checks in the window, then mean +- standard error over runs).

Usage: bench/rim_history.py --h 0.005 LABEL=GLOB [LABEL=GLOB ...]
       e.g. rz='/tmp/runs/rz_*' 3d='/tmp/runs/3d_*'   (the runs without run.auto_end, to 0.3 s)
Standard library only.
"""
import argparse
import csv
import glob
import math
import os
import statistics

WINDOWS_MS = [(50, 80), (80, 110), (110, 150), (150, 200), (200, 250), (250, 300), (150, 300)]


def load(folder):
    with open(folder + "/crater_history.csv") as f:
        rows = list(csv.DictReader(f))
    return [(float(r["t_s"]), float(r["rim_radius_m"]), float(r["depth_m"]),
             float(r["target_kinetic_fraction"])) for r in rows]


def auto_stop(history, h, window=10, kinetic=0.05):
    """Index of the check at which the automatic end would stop (the last one if never)."""
    last_r = last_d = None
    stable = 0
    for i, (_, r, d, k) in enumerate(history):
        if last_r is not None and abs(r - last_r) <= 0.5 * h and abs(d - last_d) <= 0.5 * h:
            stable += 1
        else:
            stable, last_r, last_d = 0, r, d
        if k < kinetic and stable >= window:
            return i
    return len(history) - 1


def mean_se(values):
    m = statistics.fmean(values)
    se = statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else 0.0
    return m, se


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--h", type=float, required=True, help="smoothing length of the runs [m]")
    ap.add_argument("ensembles", nargs="+", help="LABEL=GLOB of run folders")
    a = ap.parse_args()
    ens = {}
    for spec in a.ensembles:
        label, pattern = spec.split("=", 1)
        folders = sorted(f for f in glob.glob(pattern) if os.path.exists(f + "/result.json"))  # finished runs
        if not folders:
            raise SystemExit(f"rim_history: no run folder matches {pattern}")
        ens[label] = [load(f) for f in folders]
    print("At the automatic end's stop (rule applied to each history):")
    for label, hs in ens.items():
        stops = [auto_stop(x, a.h) for x in hs]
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
