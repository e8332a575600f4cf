#!/usr/bin/env python3
"""What holds a collapsing sand column back: the state of its flowing sand, snapshot by snapshot.

For each run folder of a released column (`scenes/column_collapse.json` with
`--set run.snapshots=25`), every snapshot's flowing sand (moving particles faster than 1 cm/s):
how many, the share of them at p = 0 (density at or below rho_0, where P(rho) = 0 and so the
Drucker-Prager strength f p is 0, docs/model.md 2-3), their share of the flowing kinetic energy,
the share of the others at the yield surface, and the median density change of the flowing sand.
Then the run's energy budget as shares of the potential energy released (result.json `energy`):
viscous heat, deviatoric work, the floor's take. Recorded in docs/convergence.md, column collapse.
Usage: /usr/bin/python3 bench/column_flow_state.py RUN_DIR [RUN_DIR ...]
"""
import glob
import json
import sys

import numpy as np

from vtu_snapshot import read_vtu

GRAIN_DENSITY = {"quartz": 2200.0, "glass": 2500.0}   # docs/model.md 3
FRICTION = {"quartz": 0.63, "glass": 0.42}

for run in sys.argv[1:]:
    res = json.load(open(run + "/result.json"))
    target = res["scene"]["target"]
    rho0 = (1 - target["porosity"]) * GRAIN_DENSITY[target["material"]]
    f = FRICTION[target["material"]]
    c, e = res["collapse"], res["energy"]
    print(f"{run}: {target['material']}, h = {res['scene']['resolution']['h'] * 100:.3g} cm, "
          f"a = {c['aspect_ratio']:.3f}, runout {c['runout']:.3f}")
    shares, kinetic = [], []
    for path in sorted(glob.glob(run + "/snapshot_*.vtu")):
        s = read_vtu(path)
        speed = np.linalg.norm(s["velocity"], axis=1)
        flow = (s["fixed"] == 0) & (speed > 0.01)
        if flow.sum() < 5:
            continue
        p, ke = s["pressure"][flow], 0.5 * s["mass"][flow] * speed[flow] ** 2
        free = p <= 0.0
        held = ~free
        at_yield = (s["sqrtJ2"][flow][held] >= 0.98 * f * p[held]).mean() if held.any() else float("nan")
        shares.append(free.mean())
        kinetic.append(ke[free].sum() / ke.sum())
        print(f"  t {s['t'] * 1e3:5.0f} ms  flowing {flow.sum():5d}  at p = 0 {shares[-1]:.2f} "
              f"(kinetic {kinetic[-1]:.2f})  others at yield {at_yield:.2f}  "
              f"rho / rho_0 - 1 median {np.median(s['density'][flow]) / rho0 - 1:+.1e}")
    if shares:
        print(f"  flowing sand at p = 0: {min(shares):.2f}-{max(shares):.2f} of it, "
              f"{min(kinetic):.2f}-{max(kinetic):.2f} of its kinetic energy")
    print(f"  of the {e.get('of', '?')}: viscous heat {e['viscous_heat_fraction']:.3f}, deviatoric work "
          f"{e['deviatoric_work_fraction']:.3f}, floor {e.get('boundary_work_fraction', float('nan')):.3f}")
