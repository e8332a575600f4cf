#!/usr/bin/env bash
# R_rim as the crater forms, rz against the 3d quarter, over ensembles: the rz_vs_3d scene
# (studies/rz_vs_3d.json: quartz, 100 m/s, 8 cm target) at one h, each run to 0.3 s without the
# automatic end, the projectile speed changed by k x 1e-12 m/s per member (a different but
# equally valid round-off history). Then bench/rim_history.py prints, per geometry, R_rim where
# the automatic end's rule would stop each run and the mean R_rim in time windows.
# Recorded in docs/validation.md (rz section).
# Usage: bench/rim_history.sh [h] [rz runs] [3d runs] [work folder]
#        (default 0.005 24 3; at h = 0.005 an rz run takes ~40 s, a 3d quarter run ~15 min, on
#        one core; two run at a time; an existing run folder is kept, so a stopped script resumes)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
crater=${CRATER_BIN:-$here/build/engine/crater}
h=${1:-0.005}; nrz=${2:-24}; n3d=${3:-3}; work=${4:-$here/build/rim_history_$h}
mkdir -p "$work"
common=(--quiet --threads 1 --set target.radius=0.08 --set run.end_time=0.3 --set run.auto_end=false
        --set run.allow_small_target=true --set resolution.h="$h")
one() {  # geometry k
  local g=$1 k=$2 sym=false out="$work/$1_$2"
  [ "$g" = 3d ] && sym=true
  [ -f "$out/result.json" ] && return 0
  "$crater" run "$here/scenes/quick_quartz_3d.json" --out "$out" "${common[@]}" --set geometry="$g" \
    --set symmetry.x=$sym --set symmetry.y=$sym \
    --set projectile.speed="$(/usr/bin/python3 -c "print(repr(100.0 + $k * 1e-12))")" 2>/dev/null
}
export -f one
export crater here work
export common_str="${common[*]}"
{
  for ((k = 0; k < n3d; ++k)); do echo "3d $k"; done
  for ((k = 0; k < nrz; ++k)); do echo "rz $k"; done
} | xargs -P 2 -L 1 bash -c 'common=($common_str); one "$0" "$1"'
/usr/bin/python3 "$here/bench/rim_history.py" --h "$h" rz="$work/rz_*" 3d="$work/3d_*"
