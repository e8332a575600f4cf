#!/usr/bin/env python3
"""The crater and the energy budget against h, from run folders (a study's points/* or crater
run --out folders).

Per folder: h, viscosity scheme, jitter seed; the viscous heat as a fraction of the impact
energy at 5 ms, 20 ms and the end (energy.csv), the projectile's part of it (result.json
energy.projectile_viscous_heat_fraction) and the deviatoric work; the kinetic energy left at
1 ms (what is left to dig the crater once the contact has dissipated the rest) and the floor
(d_c less the rim's height) at 3 ms (crater_history.csv); the crater at a fixed time
(crater_history.csv, the check nearest --at, default 0.1 s) and at the automatic end. Then
the mean +- standard error of each (h, scheme) group and the change of the group means from one
h to the next finer one: the convergence table of docs/validation.md.
Usage: /usr/bin/python3 bench/convergence_budget.py [--at SECONDS] DIR [DIR ...]
"""
import csv
import json
import math
import os
import sys


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def at_time(records, t, key):
    best = min(records, key=lambda r: abs(float(r["t_s"]) - t))
    return float(best[key])


def projectile_lattice(scene):
    """'' on the sand's lattice, '+fitted_projectile' for projectile_h = "fitted", else its h_p."""
    res = scene["resolution"]
    if "projectile_h" not in res or not scene.get("projectile"):
        return ""
    # In a contact zone (resolution.contact_h) the projectile is fitted to that spacing.
    r_p, h, h_p = scene["projectile"]["radius"], res.get("contact_h", res["h"]), res["projectile_h"]
    if abs(h_p - r_p / math.ceil(r_p / h - 1e-9)) <= 1e-9 * h:
        return "+fitted_projectile"
    return f"+projectile_h={100 * h_p:.4g}cm"


def one(folder, t_fixed):
    res = json.load(open(os.path.join(folder, "result.json")))
    scene, crater, energy, run = res["scene"], res["crater"], res["energy"], res["run"]
    e_imp = res["projectile"]["impact_energy_J"] * res["projectile"].get("modelled_fraction", 1.0)
    en = rows(os.path.join(folder, "energy.csv"))
    hist = rows(os.path.join(folder, "crater_history.csv"))
    visc = scene.get("viscosity", {})
    return {
        "h_cm": 100 * scene["resolution"]["h"],
        "scheme": visc.get("scheme", "published")
        + ("+" + scene["numerics"]["continuity"] + "_continuity" if "continuity" in scene.get("numerics", {}) else "")
        + projectile_lattice(scene)
        + (f"+contact_h={100 * scene['resolution']['contact_h']:.4g}cm_within_{100 * scene['resolution']['contact_radius']:.3g}cm"
           if "contact_h" in scene["resolution"] else ""),
        "seed": scene["resolution"].get("seed", 0),
        "visc_5ms": at_time(en, 0.005, "viscous_heat_J") / e_imp,
        "visc_20ms": at_time(en, 0.02, "viscous_heat_J") / e_imp,
        "visc_end": energy["viscous_heat_fraction"],
        "proj_visc_end": energy.get("projectile_viscous_heat_fraction", float("nan")),
        "dev_end": energy["deviatoric_work_fraction"],
        "kin_1ms": at_time(en, 0.001, "kinetic_J") / e_imp,
        "floor_3ms": 100 * (at_time(hist, 0.003, "depth_m") - at_time(hist, 0.003, "rim_height_m")),
        "R_rim_fixed": 100 * at_time(hist, t_fixed, "rim_radius_m"),
        "R_app_fixed": 100 * at_time(hist, t_fixed, "apparent_radius_m"),
        "d_c_fixed": 100 * at_time(hist, t_fixed, "depth_m"),
        "R_rim": 100 * crater["rim_radius_m"],
        "d_c": 100 * crater["depth_m"],
        "R_app": 100 * crater["apparent_radius_m"],
        "floor": -100 * crater.get("floor_m", float("nan")),
        "end_ms": 1000 * run["t_end_s"],
        "wall_s": run["wall_s"],
        "suspect": bool(run.get("suspect")),
    }


def mean_se(v):
    v = [x for x in v if not math.isnan(x)]
    if not v:
        return float("nan"), float("nan")
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, float("nan")
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    return m, sd / math.sqrt(len(v))


def main(argv):
    t_fixed = 0.1
    if len(argv) > 1 and argv[0] == "--at":
        t_fixed, argv = float(argv[1]), argv[2:]
    runs = []
    for d in argv:
        if os.path.exists(os.path.join(d, "result.json")):
            runs.append(one(d, t_fixed))
    keys = ["visc_5ms", "visc_20ms", "visc_end", "proj_visc_end", "dev_end", "kin_1ms", "floor_3ms", "R_rim_fixed", "R_app_fixed",
            "d_c_fixed", "R_rim", "d_c", "R_app", "floor", "end_ms", "wall_s"]
    print("h_cm scheme seed " + " ".join(keys))
    for r in sorted(runs, key=lambda r: (r["scheme"], -r["h_cm"], r["seed"])):
        print(f"{r['h_cm']:.3f} {r['scheme']} {r['seed']} " + " ".join(f"{r[k]:.4g}" for k in keys)
              + (" suspect" if r["suspect"] else ""))
    groups = {}
    for r in runs:
        if not r["suspect"]:
            groups.setdefault((r["scheme"], r["h_cm"]), []).append(r)
    print(f"\nmean +- se per (scheme, h); fixed time {t_fixed} s")
    previous = {}
    for (scheme, h) in sorted(groups, key=lambda g: (g[0], -g[1])):
        g = groups[(scheme, h)]
        cells = []
        for k in keys:
            m, se = mean_se([r[k] for r in g])
            cells.append(f"{k} {m:.4g}+-{se:.2g}")
            if k in ("R_rim", "d_c", "R_app", "R_rim_fixed", "R_app_fixed", "d_c_fixed", "kin_1ms", "floor_3ms", "floor") and (scheme, k) in previous:
                cells[-1] += f" ({100 * (m / previous[(scheme, k)] - 1):+.1f}%)"
            previous[(scheme, k)] = m
        print(f"{scheme} h={h:.3f} n={len(g)}: " + "; ".join(cells))


if __name__ == "__main__":
    main(sys.argv[1:])
