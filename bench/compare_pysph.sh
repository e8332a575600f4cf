#!/usr/bin/env bash
# Side-by-side throughput: Debian's PySPH elastic box (../shared/bench/pysph) and the engine on
# the same 40^3 = 64,000-particle block, same mean neighbour count (~75), 2 threads each.
# Prints both BENCHJSON lines and the ratio of time per right-hand-side evaluation per particle.
# Usage: bench/compare_pysph.sh [path/to/shared/bench/pysph]   (run after scripts/build.sh)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
peer=${1:-$here/../shared/bench/pysph}
dpkg-query -W -f='${Status}' python3-pysph 2>/dev/null | grep -q "install ok installed" || {
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get install -y -qq --no-install-recommends python3-pysph >/dev/null; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$peer"/bench.py "$peer"/box3d.py "$work"/
# PySPH compiles its generated code on first use (cached under $HOME/.pysph): a warm-up run
# first, so the timed run measures stepping only.
(cd "$work" && HOME="$work" OMP_NUM_THREADS=2 /usr/bin/python3 bench.py box3d --openmp --max-steps 5 \
   --nx 40 --hdx 1.3 --disable-output -q -d "$work/o0" >/dev/null 2>&1)
py=$(cd "$work" && HOME="$work" OMP_NUM_THREADS=2 /usr/bin/python3 bench.py box3d --openmp --max-steps 30 \
   --nx 40 --hdx 1.3 --disable-output -q -d "$work/o1" 2>/dev/null | grep '^BENCHJSON')
eng=$("$here"/build/bench/bench_throughput --block elastic --nx 40 --support 2.6 --threads 2 --steps 30 | grep '^BENCHJSON')
echo "$py"
echo "$eng"
/usr/bin/python3 - "$py" "$eng" <<'PY'
import json, sys
py = json.loads(sys.argv[1].split(' ', 1)[1]); en = json.loads(sys.argv[2].split(' ', 1)[1])
# PySPH's EPEC integrator evaluates the right-hand side twice per step, as the engine does.
py_us = py['step_median_s'] / 2 / py['nparticles'] * 1e6
en_us = en['us_per_rhs_eval_per_particle']
print(f"PySPH : {py['nparticles']} particles, {py['mean_neighbours_incl_self']:.1f} neighbours, "
      f"{py['step_median_s']:.3f} s/step, {py_us:.3f} us per RHS evaluation per particle")
print(f"engine: {en['nparticles']} particles, {en['mean_neighbours_incl_self']:.1f} neighbours, "
      f"{2*en['s_per_rhs_eval']:.3f} s/step, {en_us:.3f} us per RHS evaluation per particle")
print(f"ratio (PySPH / engine, time per RHS evaluation per particle): {py_us/en_us:.2f}x")
PY
