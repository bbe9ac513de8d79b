#!/usr/bin/env bash
# Every row of docs/results.md's main table, measured in one run on this machine: Hybrid A*
# (default and paper_new weights), the shipped PPO + CL + chunking policy and the ablations
# (repeat chunks, no chunking, no curriculum), then the paper's rows. RL cases run on one
# thread (time = the whole rollout on one core); Hybrid A* uses every core, 10 s per case.
#   scripts/reproduce_table.sh [SCENARIO_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
scenarios=${1:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
out=${2:-out/table}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_eval parkbench_table
mkdir -p "$out"
eval_rl() {  # label, policy, json
  build/bin/parkbench_eval --planner rl --policy "$2" --scenarios "$scenarios" --label "$1" \
    --json "$out/$3.json" --csv "$out/$3.csv"
}
eval_rl "PPO + CL + chunking (ours, shipped)" models/ppo_cl_chunk/policy.pbck ppo_cl_chunk
for name in ppo_cl_repeat ppo_cl ppo; do
  policy=models/ablations/$name/policy.pbck
  [ -f "$policy" ] || { echo "skipping $name: $policy not found"; continue; }
  case $name in
    ppo_cl_repeat) label="PPO + CL + repeat chunks (ours)";;
    ppo_cl) label="PPO + CL (ours)";;
    ppo) label="PPO (ours)";;
  esac
  eval_rl "$label" "$policy" "$name"
done
build/bin/parkbench_eval --planner hybrid_astar --scenarios "$scenarios" --threads "$(nproc)" \
  --label "Hybrid A* (ours)" --json "$out/hybrid_astar.json" --csv "$out/hybrid_astar.csv"
build/bin/parkbench_eval --planner hybrid_astar --preset paper_new --scenarios "$scenarios" \
  --threads "$(nproc)" --label "Hybrid A* (ours, paper_new)" --json "$out/hybrid_astar_paper_new.json"
reports=("$out/hybrid_astar.json" "$out/hybrid_astar_paper_new.json")
for name in ppo ppo_cl ppo_cl_repeat ppo_cl_chunk; do
  [ -f "$out/$name.json" ] && reports+=("$out/$name.json")
done
build/bin/parkbench_table "${reports[@]}" --paper | tee "$out/table.md"
