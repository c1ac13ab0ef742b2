#!/usr/bin/env bash
# Installs dependencies, builds carom and runs the main job on a bundled scene:
# simulate the three-cushion example and write its trajectory and events to out/, then draw
# the shot as a diagram and a contact sheet (out/diagram.png, out/sheet.png). Builds the Python
# module too (build/python/carom): afterwards `PYTHONPATH=build/python python3 -c "import carom"`.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target carom
if grep -q '^CAROM_WITH_PYTHON:BOOL=ON' build/CMakeCache.txt; then
  cmake --build build -j"$(nproc)" --target _carom
  echo "built the Python module: PYTHONPATH=build/python $(cat build/python/interpreter) -c 'import carom'" >&2
fi
mkdir -p out
./build/carom simulate scenes/han2005_three_cushion.json --out out/trajectory.csv --events out/events.csv
echo "wrote out/trajectory.csv and out/events.csv" >&2
if ./build/carom diagram --help >/dev/null 2>&1; then
  ./build/carom diagram scenes/han2005_three_cushion.json -o out/diagram.png
  ./build/carom sheet scenes/han2005_three_cushion.json --events -o out/sheet.png
  echo "wrote out/diagram.png and out/sheet.png" >&2
else
  echo "carom was built without the renderer (OSMesa missing): no diagram or sheet" >&2
fi
