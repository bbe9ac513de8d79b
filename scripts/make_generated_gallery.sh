#!/usr/bin/env bash
# Renders 12 generated scenes (each family at easy, medium and hard; validation seed 1000000)
# with their Hybrid A* paths into docs/gallery/generated/, with an index page README.md there.
#   scripts/make_generated_gallery.sh
set -euo pipefail
cd "$(dirname "$0")/.."
out=docs/gallery/generated
seed=1000000
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_generate parkbench_eval
rm -rf "$out" && mkdir -p "$out"
for family in rear_in head_in parallel angled; do
  for level in easy medium hard; do
    build/bin/parkbench_generate --family "$family" --level "$level" --n 1 --seed "$seed" \
      --out "$work/scenes" >/dev/null
  done
done
build/bin/parkbench_eval --planner hybrid_astar --scenarios "$work/scenes" --threads "$(nproc)" \
  --label "Hybrid A*" --svg-dir "$out" --json "$work/eval.json" | tee "$work/table.txt"
{
  echo "# Gallery: generated scenes with Hybrid A*'s paths"
  echo
  echo "Made by \`scripts/make_generated_gallery.sh\`: for each family the first kept scene of the easy,"
  echo "medium and hard level of validation seed $seed (\`parkbench_generate --family F --level L"
  echo "--n 1 --seed $seed\`), planned by \`parkbench_eval --planner hybrid_astar\` (default config,"
  echo "10 s budget). Magenta: start; cyan: target; red: obstacles; blue: the path (dashed: reverse),"
  echo "grey footprints every 2 m. The generator is described in [docs/generator.md](../../generator.md)."
  echo
  grep '^|' "$work/table.txt" || true
  echo
  for family in rear_in head_in parallel angled; do
    echo "## $family"
    echo
    echo "| easy | medium | hard |"
    echo "|---|---|---|"
    row="|"
    for level in easy medium hard; do
      f=$(cd "$out" && ls "${family}_${level}_${seed}"_*.svg | head -1)
      row="$row ![${family} ${level}]($f) |"
    done
    echo "$row"
    echo
  done
} > "$out/README.md"
