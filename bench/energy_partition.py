#!/usr/bin/env python3
"""Where the internal energy sits, body by body, from a run's VTU snapshots.

Reads the first and last snapshot of each run folder given (`"run": {"snapshots": N}`). Their
per-particle viscous_heat and deviatoric_work are the parts of internal_energy done by the
artificial viscosity and by the deviatoric stress (energy.csv's viscous_heat_J and
deviatoric_work_J, summed). The script prints, per body, the internal energy U, these two parts
and the rest, which is the pressure work left in u. Beside the rest it prints the elastic energy
that p(rho) holds at the end (docs/model.md 3 for a quartz or glass target, docs/model.md 4 for the
polycarbonate projectile): where the rest exceeds it, pressure forces have made heat. For the
target it also prints that rest on an h x h grid of starting positions next to the contact.
A 3d half or quarter (symmetry planes) is counted x2 or x4.
Recorded in docs/validation.md (rz section, "Where the dissipated energy sits").
Usage: /usr/bin/python3 bench/energy_partition.py RUN_DIR [RUN_DIR ...]
"""
import glob
import json
import re
import sys

import numpy as np

from vtu_snapshot import read_vtu


# The grains of docs/model.md 3's table: density, shear modulus, Poisson ratio.
GRAINS = {"quartz": (2200.0, 31e9, 0.17), "glass": (2500.0, 25e9, 0.20)}


def sand_elastic_energy(rho, material, phi0, n=9):
    """Specific elastic energy int p / rho^2 d rho of the sand's P(rho) (docs/model.md 3) above rho_0."""
    rho_s, G_s, nu_s = GRAINS[material]
    rho0 = (1 - phi0) * rho_s
    A = n * G_s * rho0 / (3 * np.sqrt(2) * np.pi * (1 - nu_s) * rho_s)
    grid = np.linspace(rho0, 2.0 * rho0, 40001)
    p = A * np.maximum((grid / rho0) ** (2 / 3) - 1, 0) ** 1.5
    e = np.concatenate([[0.0], np.cumsum(0.5 * (p[1:] / grid[1:] ** 2 + p[:-1] / grid[:-1] ** 2) * np.diff(grid))])
    return np.interp(rho, grid, e)


for run in sys.argv[1:]:
    snaps = sorted(glob.glob(run + "/snapshot_*.vtu"))
    s0, s1 = read_vtu(snaps[0]), read_vtu(snaps[-1])
    scene = json.load(open(run + "/result.json"))["scene"]
    rz = scene["geometry"] == "rz"
    # A 3d run through symmetry planes models a half or a quarter: count the whole body.
    mult = 1.0 if rz else 2.0 ** (int(scene["symmetry"]["x"]) + int(scene["symmetry"]["y"]))
    h = scene["resolution"]["h"]
    sand = scene["target"]["material"]
    if sand not in GRAINS or scene["projectile"]["material"] != "polycarbonate":
        sys.exit(f"{run}: this script knows the quartz and glass targets and the polycarbonate projectile only")
    print(f"{run}: t = {float(re.search(r'TimeValue.*?>(.*?)<', open(snaps[-1]).read()).group(1)) * 1e6:.0f} us, "
          f"{'rz' if rz else '3d'}, x{mult:.0f}")
    for body, name in ((0, "target"), (1, "projectile")):
        t = s1["body"] == body
        m, u = s1["mass"][t], s1["internal_energy"][t]
        visc, dev = s1["viscous_heat"][t], s1["deviatoric_work"][t]
        total = lambda a, sel=None: mult * np.sum((m * a) if sel is None else (m * a)[sel])
        line = (f"  {name:<10} U {total(u):.3f} J  viscous {total(visc):.3f}  deviatoric {total(dev):.3f}  "
                f"pressure rest {total(u - visc - dev):.3f}")
        if body == 0:
            phi0 = scene["target"]["porosity"]
            el = sand_elastic_energy(s1["density"][t], sand, phi0) - sand_elastic_energy(s0["density"][t], sand, phi0)
            line += f"  elastic P(rho) {total(el):.3f}"
        else:
            # Polycarbonate (docs/model.md 4): p = K (rho / rho_ref - 1), so int p / rho^2 d rho is
            # K (ln(rho / rho_ref) / rho_ref + 1 / rho - 1 / rho_ref); shear: J2 / (2 G rho).
            K, G, rho_ref, rho = 0.95e9, 0.93e9, 1200.0, s1["density"][t]
            el = K * (np.log(rho / rho_ref) / rho_ref + 1 / rho - 1 / rho_ref)
            line += f"  elastic p(rho) {total(el):.3f}  elastic shear {total(s1['sqrtJ2'][t] ** 2 / (2 * G * rho)):.3f}"
        print(line)
        if body == 0:
            x = s0["x"][t]
            r, z = np.hypot(x[:, 0], x[:, 1]), x[:, 2]
            rest = u - visc - dev
            print("  pressure rest [J] by starting cell (rows: depth 0-h, h-2h, ...; columns: r 0-h, h-2h, ...)")
            for k in range(3):
                cells = [total(rest, (r >= c * h) & (r < (c + 1) * h) & (z < -k * h) & (z >= -(k + 1) * h))
                         for c in range(4)]
                print("   " + " ".join(f"{c:7.3f}" for c in cells))
