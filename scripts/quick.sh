#!/usr/bin/env bash
# One command: install dependencies, build, and run the small default study (studies/quick.json:
# quartz and glass at 50, 100, 200 m/s, h = 0.5 cm, quarter targets, 5 ms; about a minute on 2
# cores), then show its status and results and write its page (open it in a browser).
# Re-running it resumes and runs nothing twice.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
./build/sweep/sweep run studies/quick.json --jobs 2 "$@"
./build/sweep/sweep status studies/quick.json
./build/sweep/sweep results studies/quick.json
echo "database: studies/quick/results.sqlite; per point: studies/quick/points/<id>/"
echo "report: $(./build/sweep/sweep report studies/quick.json --html)"
