#!/usr/bin/env bash
# One command: install dependencies, build, and run the small default impact
# (3d quartz sand, 100 m/s polycarbonate cylinder, 6 cm target, h = 0.5 cm, 5 ms).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
./build/engine/crater run scenes/quick_quartz_3d.json --out out/quick "$@"
echo "results: out/quick/result.json, out/quick/profile.csv, out/quick/energy.csv"
