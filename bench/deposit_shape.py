#!/usr/bin/env python3
"""The shape of a released column's deposit, from a run's profile.csv and result.json
(docs/convergence.md, column collapse): where the heap thins to 0.1 / 0.2 / 0.3 R0 above the
floor, the radii within which half and 90% of its volume lie, and the share of its volume in the
front thinner than 0.2 R0. The engine's runout is the deposit's extent, the farthest grounded
particle (engine/measure/column_collapse.cpp); these say whether the heap's body or its thin
front is what moves with h.

Usage: /usr/bin/python3 bench/deposit_shape.py RUN_DIR [RUN_DIR ...]
       (a sweep's workdir/points/* folders, or crater run --out folders of column scenes)
"""
import csv
import json
import math
import os
import sys


def shape(folder):
    result = json.load(open(folder + "/result.json"))
    scene = json.load(open(folder + "/scene.json")) if os.path.exists(folder + "/scene.json") else {}
    c = result["collapse"]
    rows = list(csv.DictReader(open(folder + "/profile.csv")))
    r = [float(x["r_m"]) for x in rows]
    z = [float(x["z_surface_m"]) for x in rows]
    z0 = [float(x["z_initial_m"]) for x in rows]
    b = r[1] - r[0]
    # The floor's top, as column_collapse.cpp puts the release's height above it.
    floor = max(v for v in z0 if math.isfinite(v)) + 0.5 * b - c["initial"]["height_m"]
    R0 = c["initial"]["radius_m"]
    t = [(v + 0.5 * b - floor) if math.isfinite(v) else 0.0 for v in z]
    # The heap: bins from the axis, one empty bin allowed, two end it (as depositShape).
    end = 0
    for k in range(len(t)):
        if t[k] > 0.0:
            end = k + 1
        elif k + 1 >= len(t) or t[k + 1] == 0.0:
            break
    t = t[:end] + [0.0] * (len(t) - end + 1)
    r = r + [r[-1] + b]

    def at_thickness(f):
        th = f * R0
        ks = [k for k in range(end) if t[k] >= th]
        if not ks:
            return float("nan")
        k = ks[-1]
        return (r[k] + (r[k + 1] - r[k]) * (t[k] - th) / (t[k] - t[k + 1]) - R0) / R0

    vol = [2 * math.pi * ri * ti * b for ri, ti in zip(r[:end], t[:end])]
    total = sum(vol)

    def volume_radius(f):
        acc = 0.0
        for k, v in enumerate(vol):
            if acc + v >= f * total:
                return (r[k] - 0.5 * b + b * (f * total - acc) / v) / R0
            acc += v
        return float("nan")

    front = sum(v for v, ti in zip(vol, t) if ti < 0.2 * R0) / total
    return {
        "material": scene.get("target", {}).get("material", ""),
        "h_cm": 100 * scene.get("resolution", {}).get("h", float("nan")),
        "a": c["aspect_ratio"], "runout": c["runout"],
        "r_t0.1": at_thickness(0.1), "r_t0.2": at_thickness(0.2), "r_t0.3": at_thickness(0.3),
        "r50": volume_radius(0.5), "r90": volume_radius(0.9), "front_volume": front,
        "H_final": c["final_height_over_R0"],
    }


if __name__ == "__main__":
    keys = ["material", "h_cm", "a", "runout", "r_t0.1", "r_t0.2", "r_t0.3", "r50", "r90", "front_volume", "H_final"]
    print(" ".join(keys), "(runout and r_t: (R - R0)/R0; r50, r90: R/R0; front_volume: share thinner than 0.2 R0)")
    rows = [shape(f.rstrip("/")) for f in sys.argv[1:]]
    rows.sort(key=lambda s: (s["material"], round(s["a"], 1), -s["h_cm"]))
    for s in rows:
        print(" ".join(s[k] if isinstance(s[k], str) else f"{s[k]:.3f}" for k in keys))
