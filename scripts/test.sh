#!/usr/bin/env bash
# Installs dependencies, builds carom and its tests, and runs the test suite (ctest: the Catch2
# cases, the include check of the module graph `module_includes`, and `install_and_find_package`,
# which installs into a temporary prefix and builds a consumer with find_package, and the Python
# module's pytest suite `python_api`, notebooks `python_notebook` and script `python_example`):
# once in Release, once under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan, -O1, no
# renderer, no Python module: the sanitizers are for the physics, files and CLI; any report fails
# the run).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
jobs="$(nproc)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCAROM_WERROR=ON -DCAROM_WITH_PYTHON=ON >/dev/null
cmake --build build -j"$jobs"
(cd build && ctest --output-on-failure -j"$jobs")
# the Python tests ran above; never let a build without them pass quietly
# (the listing is read whole first: grep -q closing the pipe early would fail it under pipefail)
listed="$(cd build && ctest -N)"
grep -q 'python_api' <<<"$listed" || { echo "test.sh: the Python tests are missing" >&2; exit 1; }

cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCAROM_SANITIZE=ON -DCAROM_WITH_RENDER=OFF -DCAROM_WITH_BENCH=OFF -DCAROM_WITH_PYTHON=OFF >/dev/null
cmake --build build-asan -j"$jobs" --target carom carom_tests
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# the diagnosis tests run thousands of simulations (minutes under ASan); the code they use is
# covered there by the fit and synth tests. Batteries that repeat one reading over many shots
# (one to two minutes each under ASan) stay in the Release run; under ASan the smaller test of
# the same code runs: the slow-rebound and cloth-scale contact batteries (the slow and corner
# contacts test), the carried-spin throw battery (the hidden ball-ball friction test), the far
# starts of rail_formula (its other fits). The install test ran in the Release build.
(cd build-asan && ctest --output-on-failure -j"$jobs" \
  -E '^(diagnose|carom synth, fit and diagnose|install_and_find_package|empirical: slow rebounds read from the point|empirical: contacts read on a cloth twice|empirical: the ball-ball throw is read with the striker|rail_formula: fits from a battery of far starts)')
