#!/usr/bin/env python3
"""The projectile through its first contact with the sand, from a run's VTU snapshots.

Per run folder (crater run --out DIR with `--set run.snapshots=N` over a short end_time), per
snapshot: the time, the projectile's mass-weighted mean vertical velocity, the spread of its
particles' vertical velocities, and the depth of its centre of mass and of its lowest particle
below the level. The crater's floor is set by what the projectile keeps of its speed after its
first ~0.1 ms (docs/convergence.md); this shows that step at each h side by side.
Usage: /usr/bin/python3 bench/projectile_contact.py DIR [DIR ...]
"""
import glob
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from vtu_snapshot import read_vtu  # noqa: E402

PROJECTILE = 1  # Body::kProjectile


def main(dirs):
    for d in dirs:
        result = os.path.join(d, "result.json")
        scene = json.load(open(result))["scene"] if os.path.exists(result) else json.load(open(os.path.join(d, "scene.json")))
        res = scene.get("resolution", {})
        scheme = scene.get("viscosity", {}).get("scheme", "published")
        print(f"{d}: h = {100 * res.get('h', float('nan')):.4g} cm, projectile_h = "
              f"{100 * res.get('projectile_h', res.get('h', float('nan'))):.4g} cm, {scheme}")
        print("   t_ms   vz_mean  vz_min  vz_max  z_com_cm  bottom_cm")
        for f in sorted(glob.glob(os.path.join(d, "snapshot_*.vtu"))):
            s = read_vtu(f)
            p = s["body"] == PROJECTILE
            m = s["mass"][p]
            vz = s["velocity"][p, 2]
            z = s["x"][p, 2]
            print(f"  {1e3 * s['t']:6.3f} {(m * vz).sum() / m.sum():8.2f} {vz.min():7.1f} {vz.max():7.1f} "
                  f"{100 * (m * z).sum() / m.sum():8.3f} {100 * z.min():10.3f}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
