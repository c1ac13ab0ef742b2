#!/usr/bin/env bash
# Installs dependencies, builds carom and runs the main job on a bundled scene:
# simulate the three-cushion example and write its trajectory and events to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target carom
mkdir -p out
./build/carom simulate scenes/han2005_three_cushion.json --out out/trajectory.csv --events out/events.csv
echo "wrote out/trajectory.csv and out/events.csv" >&2
