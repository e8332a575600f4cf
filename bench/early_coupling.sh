#!/usr/bin/env bash
# How much of the impact the target has taken up, rz against the 3d quarter, at each h given:
# the quick quartz scene (polycarbonate cylinder r_p = 0.5 cm at 100 m/s) on a 4 cm target,
# 150 us after contact, before the crater forms but after the projectile has given most of its
# energy away. Prints the target's and the projectile's kinetic energy (energy.csv:
# kinetic_J - projectile_kinetic_J, projectile_kinetic_J) as fractions of the impact energy.
# The shock reaches the 4 cm wall within this time in both geometries alike: this compares the
# two discretisations, it is not a crater run. Recorded in docs/validation.md (rz section).
# Usage: bench/early_coupling.sh [h ...]   (default 0.005 0.0025 0.00125; run after scripts/build.sh;
#        the 3d quarter at h = 0.000625 takes about 8 minutes on 2 cores)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
crater=${CRATER_BIN:-$here/build/engine/crater}
hs=("$@")
[ ${#hs[@]} -gt 0 ] || hs=(0.005 0.0025 0.00125)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
common=(--quiet --threads 2 --set target.radius=0.04 --set run.end_time=0.00015 --set run.auto_end=false
        --set run.energy_interval=0.000005 --set run.allow_small_target=true)
printf '%-10s %-8s %10s %12s %12s %8s\n' h geometry particles KE_target KE_projectile wall_s
for h in "${hs[@]}"; do
  for g in rz 3d; do
    sym=false; [ "$g" = 3d ] && sym=true
    out="$work/$g-$h"
    "$crater" run "$here/scenes/quick_quartz_3d.json" --out "$out" "${common[@]}" --set geometry=$g \
      --set symmetry.x=$sym --set symmetry.y=$sym --set resolution.h="$h" 2>/dev/null
    /usr/bin/python3 - "$out" "$h" "$g" <<'PY'
import csv, json, sys
out, h, g = sys.argv[1:]
rows = list(csv.DictReader(open(out + "/energy.csv")))
e0 = float(rows[0]["kinetic_J"]); last = rows[-1]
kp = float(last["projectile_kinetic_J"]); kt = float(last["kinetic_J"]) - kp
r = json.load(open(out + "/result.json"))["run"]
name = "rz" if g == "rz" else "3d/4"
print(f"{h:<10} {name:<8} {r['particles']:>10} {kt / e0:>12.4f} {kp / e0:>12.4f} {r['wall_s']:>8.1f}")
PY
  done
done
