#!/usr/bin/env bash
# Driver overhead per point (expand, schedule, ingest): a study of N trivial points (an unstruck
# 3 cm target without gravity, 1e-5 s), so that the engine's own time is small, run with
# --jobs 2. Prints sweep's own measurement and the wall time per point.
#   bench/sweep_overhead.sh [N=40]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-40}
dir=$(mktemp -d)
speeds=$(python3 -c "print(','.join(str(0.30 + 0.19 * k / $n) for k in range($n)))")
cat > "$dir/overhead.json" <<JSON
{ "name": "overhead",
  "base": { "geometry": "3d", "projectile": null, "gravity": 0.0,
            "target": { "shape": "hemisphere", "radius": 0.03, "material": "quartz" },
            "resolution": { "h": 0.005 }, "run": { "end_time": 1e-5 } },
  "grid": { "target.porosity": [$speeds] } }
JSON
start=$(date +%s.%N)
build/sweep/sweep run "$dir/overhead.json" --workdir "$dir/work" --jobs 2 2>&1 | grep -E "overhead|points done"
end=$(date +%s.%N)
python3 -c "print(f'wall per point (engine included): {1e3 * ($end - $start) / $n:.1f} ms for $n points')"
build/sweep/sweep query "$dir/overhead.json" --workdir "$dir/work" \
  "SELECT ROUND(AVG(value) * 1000, 1) AS engine_wall_ms FROM study_metrics WHERE name = 'run.wall_s'"
rm -rf "$dir"
