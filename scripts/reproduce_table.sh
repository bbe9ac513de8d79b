#!/usr/bin/env bash
# Every row of docs/results.md's main table, measured in one run on this machine: Hybrid A*
# (the paper's configuration, preset paper, and paper_new weights), the primitive A* expert, the shipped policy (PPO + CL along
# demonstrations + chunking) greedy and with the test-time aids (safety shield, goal shot,
# sampled retries; docs/results.md, "Test-time aids"), its behaviour-cloning start,
# the rollout-curriculum runs (chunking, repeat chunks, no chunking, no curriculum) and the
# policy-guided search rl_search, then the paper's rows. RL cases run on
# one thread (time = the whole rollout on one core); the searches use every core, 10 s per case.
#   scripts/reproduce_table.sh [SCENARIO_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
scenarios=${1:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
out=${2:-out/table}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_eval parkbench_table
mkdir -p "$out"
eval_rl() {  # label, policy, json, [extra parkbench_eval flags]
  build/bin/parkbench_eval --planner rl --policy "$2" --scenarios "$scenarios" --label "$1" \
    --json "$out/$3.json" --csv "$out/$3.csv" "${@:4}"
}
eval_rl "PPO + demo CL + chunking + BC term (ours, shipped)" models/ppo_cl_chunk_demo/policy.pbck \
  ppo_cl_chunk_demo
eval_rl "the same + safety shield (ours, shipped, --preset shielded)" \
  models/ppo_cl_chunk_demo/policy.pbck ppo_cl_chunk_demo_shielded --preset shielded
eval_rl "the same + shield + goal shot (ours, shipped, --preset shielded_shot)" \
  models/ppo_cl_chunk_demo/policy.pbck ppo_cl_chunk_demo_shot --preset shielded_shot
eval_rl "the same + shield + goal shot + retries (ours, shipped, --preset retry)" \
  models/ppo_cl_chunk_demo/policy.pbck ppo_cl_chunk_demo_retry --preset retry
eval_rl "behaviour cloning only (its start)" experiments/ppo_cl_chunk_demo/bc_policy.pbck bc_only \
  --cl "✗"
eval_rl "PPO + rollout CL + chunking (ours)" experiments/ppo_cl_chunk/policy.pbck ppo_cl_chunk
# Policy-guided search (rl_search) with the shipped default policy, then Hybrid A* where its tree
# holds no path; one thread, as the RL rows.
build/bin/parkbench_eval --planner rl_search --policy models/generalist/policy.pbck \
  --scenarios "$scenarios" --threads 1 --label "rl_search: policy-guided search + Hybrid A* (ours)" \
  --json "$out/rl_search.json" --csv "$out/rl_search.csv"
for name in ppo_cl_repeat ppo_cl ppo; do
  policy=experiments/ablations/$name/policy.pbck
  [ -f "$policy" ] || { echo "skipping $name: $policy not found"; continue; }
  case $name in
    ppo_cl_repeat) label="PPO + rollout CL + repeat chunks (ours)";;
    ppo_cl) label="PPO + rollout CL (ours)";;
    ppo) label="PPO (ours)";;
  esac
  eval_rl "$label" "$policy" "$name"
done
build/bin/parkbench_eval --planner hybrid_astar --preset paper --scenarios "$scenarios" --threads "$(nproc)" \
  --label "Hybrid A* (ours)" --json "$out/hybrid_astar.json" --csv "$out/hybrid_astar.csv"
build/bin/parkbench_eval --planner hybrid_astar --preset paper_new --scenarios "$scenarios" \
  --threads "$(nproc)" --label "Hybrid A* (ours, paper_new)" --json "$out/hybrid_astar_paper_new.json"
build/bin/parkbench_eval --planner primitive_astar --scenarios "$scenarios" --threads "$(nproc)" \
  --set heuristic_weight=2.0,xy_resolution_m=0.15,yaw_resolution_deg=3.0 \
  --label "primitive A* (the expert, weight 2)" --json "$out/primitive_astar.json" \
  --csv "$out/primitive_astar.csv"
reports=("$out/hybrid_astar.json" "$out/hybrid_astar_paper_new.json" "$out/primitive_astar.json")
for name in ppo ppo_cl ppo_cl_repeat ppo_cl_chunk bc_only ppo_cl_chunk_demo ppo_cl_chunk_demo_shielded \
  ppo_cl_chunk_demo_shot ppo_cl_chunk_demo_retry rl_search; do
  [ -f "$out/$name.json" ] && reports+=("$out/$name.json")
done
build/bin/parkbench_table "${reports[@]}" --paper | tee "$out/table.md"
