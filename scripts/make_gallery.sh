#!/usr/bin/env bash
# Renders the shipped policy's (greedy, and with --preset retry) and Hybrid A*'s paths on every
# ParkBench scenario (as the paper's appendix G) and two attention maps, into docs/gallery/, with an index page
# docs/gallery/README.md.
#   scripts/make_gallery.sh [POLICY] [SCENARIO_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
policy=${1:-models/ppo_cl_chunk_demo/policy.pbck}
scenarios=${2:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
out=docs/gallery
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_eval parkbench_attention
rm -rf "$out" && mkdir -p "$out/rl" "$out/rl_retry" "$out/hybrid_astar"
build/bin/parkbench_eval --planner rl --policy "$policy" --scenarios "$scenarios" \
  --label "PPO + CL + chunking" --svg-dir "$out/rl" --json "$out/rl/eval.json"
build/bin/parkbench_eval --planner rl --preset retry --policy "$policy" --scenarios "$scenarios" \
  --label "PPO + CL + chunking + shield + goal shot + retries" --svg-dir "$out/rl_retry" \
  --json "$out/rl_retry/eval.json"
build/bin/parkbench_eval --planner hybrid_astar --scenarios "$scenarios" --threads "$(nproc)" \
  --label "Hybrid A*" --svg-dir "$out/hybrid_astar" --json "$out/hybrid_astar/eval.json"
# Attention at the first and at the last decision, for the first two scenarios in name order.
attention=()
for file in $(ls "$scenarios"/*.json | head -2); do
  name=$(basename "$file" .json)
  for decision in 0 -1; do
    tag=$([ "$decision" = 0 ] && echo start || echo last)
    build/bin/parkbench_attention --policy "$policy" "$file" --decision "$decision" \
      -o "$out/attention_${name}_${tag}.svg"
    attention+=("attention_${name}_${tag}.svg")
  done
done
{
  echo "# Gallery: the shipped policy and Hybrid A* on all ParkBench scenarios"
  echo
  echo "Made by \`scripts/make_gallery.sh $policy $scenarios\`. Magenta: logged start; cyan:"
  echo "target; red: obstacles; blue: the planned path (dashed: reverse), grey footprints every 2 m."
  echo "Failed cases say so in their title. The obstacle geometry is ParkBench's (CC-BY-NC-4.0,"
  echo "by its authors; source and pinned commit in \`scripts/download_parkbench.sh\`)."
  echo
  echo "## Attention maps"
  echo
  echo "Cross-attention weights (mean over the 2 heads) over the observed points (one per non-empty sector, up to 64), the 20"
  echo "heaviest ringed; the magenta car is the ego at that decision."
  echo
  for f in "${attention[@]}"; do echo "![$f]($f)"; done
  echo
  for planner in rl rl_retry hybrid_astar; do
    echo "## Paths: $planner"
    echo
    echo "| | | |"
    echo "|---|---|---|"
    row=()
    for f in "$out/$planner"/*.svg; do
      row+=("![$(basename "$f" .svg)]($planner/$(basename "$f"))")
      if [ ${#row[@]} -eq 3 ]; then echo "| ${row[0]} | ${row[1]} | ${row[2]} |"; row=(); fi
    done
    case ${#row[@]} in
      1) echo "| ${row[0]} | | |";;
      2) echo "| ${row[0]} | ${row[1]} | |";;
    esac
    echo
  done
} > "$out/README.md"
echo "wrote $out/README.md"
