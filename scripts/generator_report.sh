#!/usr/bin/env bash
# The numbers and the plot of docs/generator.md:
#  1. ParkBench (if present) against a generated rear_in/medium set of 200 scenes (training seed
#     0): table docs/generator/measure.md, plot docs/generator/measure.svg; the same against
#     rear_in/dead_end: measure_dead_end.md / .svg;
#  2. the solvability check's discard rate and cost per family and level, 50 scenes each
#     (training seed 0): docs/generator/discard_rates.md.
#   scripts/generator_report.sh [THREADS] [N]
set -euo pipefail
cd "$(dirname "$0")/.."
threads=${1:-$(nproc)}
n=${2:-50}
parkbench=${PARKBENCH_DATA:-../shared/parkbench/rear_in}
out=docs/generator
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_generate
mkdir -p "$out"
gen=build/bin/parkbench_generate

for level in medium dead_end; do
  suffix=$([ "$level" = medium ] && echo "" || echo "_$level")
  "$gen" --family rear_in --level "$level" --n 200 --seed 0 --threads "$threads" \
    --out "$work/generated_rear_in$suffix"
  if [ -d "$parkbench" ]; then
    "$gen" --measure "$parkbench" --measure-against "$work/generated_rear_in$suffix" \
      --table "$out/measure$suffix.md" --plot "$out/measure$suffix.svg" 2>/dev/null
  else
    echo "no ParkBench copy at $parkbench: measuring the generated set only" >&2
    "$gen" --measure "$work/generated_rear_in$suffix" --table "$out/measure$suffix.md" \
      --plot "$out/measure$suffix.svg"
  fi
done

{
  echo "| family | level | kept | candidates | discarded | discard rate | generate [s] | check [s] | check per candidate [s] |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for family in rear_in head_in parallel angled; do
    for level in easy medium hard dead_end; do
      line=$("$gen" --family "$family" --level "$level" --n "$n" --seed 0 --threads "$threads" \
        --out "$work/$family.$level" | tail -1)
      # "candidates C, discarded D (R %), generate G s, check K s"
      read -r c d r g k <<<"$(echo "$line" | sed -E 's/candidates ([0-9]+), discarded ([0-9]+) \(([0-9.]+) %\), generate ([0-9.]+) s, check ([0-9.]+) s/\1 \2 \3 \4 \5/')"
      per=$(awk -v k="$k" -v c="$c" -v t="$threads" 'BEGIN { printf "%.3f", k * t / c }')
      echo "| $family | $level | $n | $c | $d | $r % | $g | $k | $per |"
    done
  done
} | tee "$out/discard_rates.md"
echo "threads: $threads (check per candidate = check wall time x threads / candidates)" >&2
