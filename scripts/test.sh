#!/usr/bin/env bash
# One command: install dependencies, build, run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh --with-browser  # the report test renders the page in Chromium
./scripts/build.sh
cd build && ctest --output-on-failure -j 2 "$@"
