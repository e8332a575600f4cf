#!/usr/bin/env bash
# Configure and build craterlab (Release, x86-64-v3) into ./build.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" 2>&1 | grep -vE '^\[ *[0-9]+%\]' || true
test -x build/engine/crater
