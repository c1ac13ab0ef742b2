#!/usr/bin/env bash
# Peak memory and wall time of compare, fit, diagnose and empirical against the rows of a
# measurement (docs/robustness.md, "Big measurements"). Makes synthetic measurements of the
# bundled three-cushion shot at rising frame rates (10 k, 100 k, 1 M and 2 M rows), runs each
# command on each under /usr/bin/time and prints a Markdown table. Minutes on 2 cores; not part
# of the test suite.
#   scripts/memory_bench.sh            # every size, every command
#   ROWS="10000 100000" scripts/memory_bench.sh
#   COMMANDS="compare fit" scripts/memory_bench.sh
#   FORMAT=mywebsport ENTRIES="10 100 1000 2000" scripts/memory_bench.sh
# FORMAT=mywebsport: MyWebSport match files instead (JSON, docs/measurements.md), the bundled
# match-table shot at 50 Hz (about 2 000 coordinates) repeated as ENTRIES tracked shots of one
# match; the commands read the first. ENTRIES=2000 makes a file near the 256 MB limit.
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
bin="${CAROM:-$src/build/carom}"
scene="$src/scenes/han2005_three_cushion.json"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rows_list="${ROWS:-10000 100000 1000000 2000000}"
format="${FORMAT:-carom}"
if [ "$format" = mywebsport ]; then
  scene="$src/scenes/match_three_cushion.json"
  rows_list="${ENTRIES:-10 100 1000 2000}"
fi
commands="${COMMANDS:-compare fit diagnose empirical}"
# the shot with the hidden rail lasts 13.42 s with 3 balls: rows = 3 x 13.42 x fps (+1 per ball)
duration=13.42
echo "| rows | file (MB) | command | peak RSS (MB) | wall (s) | exit | thinned to |"
echo "|---:|---:|---|---:|---:|---:|---:|"
# a MyWebSport match file of $2 entries, each the shot of carom CSV $1 (t,ball,x,y), into $3
mywebsport_match() {
  python3 - "$1" "$2" "$3" <<'PY'
import csv, sys
rows, entries, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
colour = {"white": 1, "yellow": 2, "red": 3}
balls = {}
for r in csv.DictReader(open(rows)):
    balls.setdefault(r["ball"], []).append(
        '{"DeltaT_500us": %d, "X": %.6f, "Y": %.6f}' % (round(float(r["t"]) / 5e-4), float(r["x"]) / 2.84, float(r["y"]) / 1.42))
sets = ",\n".join('{"BallColor": %d, "Coords": [%s]}' % (colour.get(b, 9), ",\n".join(c)) for b, c in balls.items())
with open(out, "w") as f:
    f.write('{"Match": {"Sets": [{"Entries": [\n')
    for k in range(entries):
        f.write('%s{"PathTrackingId": %d, "PathTracking": {"DataSets": [%s]}}' % ("," if k else "", k + 1, sets))
    f.write("]}]}}\n")
PY
}
for rows in $rows_list; do
  if [ "$format" = mywebsport ]; then
    m="$work/m_$rows.json"
    "$bin" synth "$scene" --fps 50 --noise 0.001 --effect rail_constant:e=0.75 -o "$work/shot.csv" >/dev/null 2>&1
    mywebsport_match "$work/shot.csv" "$rows" "$m"
  else
    fps=$(awk -v r="$rows" -v d="$duration" 'BEGIN { printf "%.6g", r / (3 * d) }')
    m="$work/m_$rows.csv"
    "$bin" synth "$scene" --fps "$fps" --noise 0.001 --effect rail_constant:e=0.75 -o "$m" >/dev/null 2>&1
  fi
  n=$([ "$format" = mywebsport ] && grep -o DeltaT_500us "$m" | wc -l || echo $(($(wc -l <"$m") - 1)))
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
