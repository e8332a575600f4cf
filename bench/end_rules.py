#!/usr/bin/env python3
"""Where would a run have stopped, and what crater would it have reported? Replays stopping rules
on the crater histories (crater_history.csv) of runs made to the end time without the automatic
end (run.auto_end = false), and prints, per rule, the range of the stops and the mean R_rim, d_c
and apparent radius over the runs with their standard error as % of the mean.

The rules: fixed times; the automatic end (engine/measure/crater_history.hpp: the apparent volume
grown by at most 2% over a window of 10 checks with the bed's kinetic energy below 5% of the impact energy,
then 10 checks more), and its variants; the earlier rule (apparent radius 1%, volume 3%, R_rim 2%,
d_c 3% all held over the window). docs/validation.md, "The automatic end".

Usage: bench/end_rules.py 'WORKDIR/points/*'   (run folders holding result.json)
Standard library only.
"""
import argparse
import csv
import glob
import math
import os
import statistics

MEASURES = [("R_rim", "rim_radius_m"), ("d_c", "depth_m"), ("R_app", "apparent_radius_m")]


def load(folder):
    """The checks of one run: a list of dicts of floats, crater_history.csv's columns."""
    with open(os.path.join(folder, "crater_history.csv")) as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def held(history, keys, tolerances, window=10, kinetic=0.05, grow_only=False):
    """Index of the first check at which every measure in `keys` has stayed within its tolerance
    (a fraction) of its value at the start of a window of `window` checks (with `grow_only`, has
    grown by no more than it), with the bed's kinetic energy below `kinetic`; None if never. A
    measure absent (0) at both ends is no change."""
    start, stable = None, 0
    for i, s in enumerate(history):
        now = [s[k] for k in keys]
        same = start is not None and all(
            (a == 0.0 and b == 0.0) or (a > 0.0 and b > 0.0 and (a - b if grow_only else abs(a - b)) <= t * b)
            for a, b, t in zip(now, start, tolerances))
        if same:
            stable += 1
        else:
            stable, start = 0, now
        if s["bed_kinetic_fraction"] < kinetic and stable >= window:
            return i
    return None


def automatic_end(history, tolerance=0.02, settle=10):
    """The engine's rule: the apparent volume formed (grown by no more than `tolerance` over a
    window), then `settle` checks more (the last check if it never stops)."""
    formed = held(history, ["apparent_volume_m3"], [tolerance], grow_only=True)
    return len(history) - 1 if formed is None else min(len(history) - 1, formed + settle)


def earlier_rule(history):
    """The rule before 4dd7bf2: all four measures held a window."""
    i = held(history, ["apparent_radius_m", "apparent_volume_m3", "rim_radius_m", "depth_m"],
             [0.01, 0.03, 0.02, 0.03])
    return len(history) - 1 if i is None else i


def at_time(history, t):
    return min(range(len(history)), key=lambda i: abs(history[i]["t_s"] - t))


def row(label, runs, stops):
    cells = []
    for name, key in MEASURES:
        v = [100.0 * h[i][key] for h, i in zip(runs, stops)]
        m = statistics.fmean(v)
        se = statistics.stdev(v) / math.sqrt(len(v)) if len(v) > 1 else 0.0
        cells.append(f"{name} {m:.2f} ± {100.0 * se / m:.1f}%")
    t = [1000.0 * h[i]["t_s"] for h, i in zip(runs, stops)]
    print(f"{label:<40} ends {min(t):5.0f}-{max(t):3.0f} ms | " + " | ".join(cells))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folders", nargs="+", help="run folders or globs")
    a = ap.parse_args()
    folders = sorted({f for p in a.folders for f in glob.glob(p) if os.path.exists(os.path.join(f, "result.json"))})
    if not folders:
        raise SystemExit("end_rules: no finished run folder matches")
    runs = [load(f) for f in folders]
    print(f"{len(runs)} runs")
    for t_ms in (90, 120, 150, 300):
        row(f"fixed {t_ms} ms", runs, [at_time(h, t_ms / 1000.0) for h in runs])
    row("earlier rule (all four held)", runs, [earlier_rule(h) for h in runs])
    for settle in (0, 10, 20):
        row(f"volume formed, then {settle} checks" + (" (the rule)" if settle == 10 else ""), runs,
            [automatic_end(h, settle=settle) for h in runs])


if __name__ == "__main__":
    main()
