#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang (ASan + UBSan) in build-fuzz and runs
# each for SECONDS (default 60). Seeds: tests/fuzz/corpus/<target> (and the bundled scenes for
# the scene reader); new inputs go to build-fuzz/corpus/<target>. Exits non-zero on any crash,
# leak, hang (an input running longer than 10 s) or out-of-memory; the reproducer is left in
# build-fuzz/findings/<target>/.
#   scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
build=build-fuzz
CXX=clang++ CC=clang cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCAROM_WITH_FUZZ=ON \
  -DCAROM_SANITIZE=ON -DCAROM_WITH_RENDER=OFF -DCAROM_WITH_BENCH=OFF >/dev/null
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in tests/fuzz/fuzz_*.cpp; do targets+=("$(basename "$f" .cpp)"); done
fi
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"

status=0
for t in "${targets[@]}"; do
  name="${t#fuzz_}"
  corpus="$build/corpus/$name" findings="$build/findings/$name"
  mkdir -p "$corpus" "$findings"
  seeds=("tests/fuzz/corpus/$name")
  [ "$name" = scene ] && seeds+=(scenes)
  echo "== $t: ${seconds} s"
  if ! "$build/$t" "$corpus" "${seeds[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=16384 -artifact_prefix="$findings/" -print_final_stats=1 >"$build/$name.log" 2>&1; then
    echo "   FAILED: see $build/$name.log and $findings/"
    status=1
  fi
  grep -E "^(#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss_mb)" "$build/$name.log" | sed 's/^/   /' || true
done
exit $status
