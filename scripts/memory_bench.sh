#!/usr/bin/env bash
# Peak memory and wall time of compare, fit, diagnose and empirical against the rows of a
# measurement (docs/robustness.md, "Big measurements"). Makes synthetic measurements of the
# bundled three-cushion shot at rising frame rates (10 k, 100 k, 1 M and 2 M rows), runs each
# command on each under /usr/bin/time and prints a Markdown table. Minutes on 2 cores; not part
# of the test suite.
#   scripts/memory_bench.sh            # every size, every command
#   ROWS="10000 100000" scripts/memory_bench.sh
#   COMMANDS="compare fit" scripts/memory_bench.sh
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
bin="${CAROM:-$src/build/carom}"
scene="$src/scenes/han2005_three_cushion.json"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rows_list="${ROWS:-10000 100000 1000000 2000000}"
commands="${COMMANDS:-compare fit diagnose empirical}"
# the shot with the hidden rail lasts 13.42 s with 3 balls: rows = 3 x 13.42 x fps (+1 per ball)
duration=13.42
echo "| rows | file (MB) | command | peak RSS (MB) | wall (s) | exit | thinned to |"
echo "|---:|---:|---|---:|---:|---:|---:|"
for rows in $rows_list; do
  fps=$(awk -v r="$rows" -v d="$duration" 'BEGIN { printf "%.6g", r / (3 * d) }')
  m="$work/m_$rows.csv"
  "$bin" synth "$scene" --fps "$fps" --noise 0.001 --effect rail_constant:e=0.75 -o "$m" >/dev/null 2>&1
  n=$(($(wc -l <"$m") - 1))
  mb=$(awk -v b="$(stat -c %s "$m")" 'BEGIN { printf "%.1f", b / 1048576 }')
  for c in $commands; do
    out="$work/out_${c}_$rows"
    case "$c" in
      compare) args=(compare "$scene" "$m" --fit-initial --report "$out") ;;
      fit) args=(fit "$scene" "$m" --out "$out") ;;
      diagnose) args=(diagnose "$scene" "$m" --report "$out" --quiet) ;;
      empirical) args=(empirical "$scene" "$m" --out "$out") ;;
    esac
    set +e
    /usr/bin/time -f "%M %e" -o "$work/time" "$bin" "${args[@]}" >"$work/stdout" 2>"$work/stderr"
    rc=$?
    set -e
    read -r kb secs <"$work/time" || true
    thinned=$(grep -o 'became [0-9]*' "$work/stderr" | head -1 | awk '{print $2}' || true)
    printf "| %d | %s | %s | %.0f | %.1f | %d | %s |\n" "$n" "$mb" "$c" "$(awk -v k="$kb" 'BEGIN { print k / 1024 }')" \
      "$secs" "$rc" "${thinned:--}"
  done
  rm -f "$m"
done
