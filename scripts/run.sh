#!/usr/bin/env bash
# Sets up, builds and runs the main job: the paper's walking trial (10 s, 500 ms cycle).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
BUILD=${BUILD_DIR:-build}
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD" -j2 --target salamander-sim salamander_plugins
exec "$BUILD/tools/salamander-sim" --config walking --summary-json "$BUILD/walking-summary.json" "$@"
