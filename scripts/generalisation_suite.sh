#!/usr/bin/env bash
# The numbers of docs/suite.md: Hybrid A*, the primitive A* expert and the two shipped policies
# (the default generalist and the ParkBench-trained one; greedy and --preset retry) on every set of the default suite (configs/suites/
# generalisation.json: ParkBench logged starts, a generated 50-scene test set per family, the
# TPCAP cases with the ParkBench car, the bundled scenarios), 10 s per case.
#   scripts/generalisation_suite.sh [OUT_DIR] [THREADS]
# Run from anywhere; the suite's folders are taken relative to the repository root.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/suite}
threads=${2:-$(nproc)}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_eval
mkdir -p "$out"
run() {  # name, then parkbench_eval flags
  local name=$1
  shift
  build/bin/parkbench_eval --suite generalisation --threads "$threads" --time-budget 10 \
    --json "$out/$name.json" "$@" | tee "$out/$name.md"
}
run hybrid_astar --planner hybrid_astar --label "Hybrid A*"
run primitive_astar --planner primitive_astar \
  --set heuristic_weight=2.0,xy_resolution_m=0.15,yaw_resolution_deg=3.0 \
  --label "primitive A* (the expert, weight 2)"
run rl_greedy --planner rl --label "generalist (default policy, greedy)"
run rl_retry --planner rl --preset retry --label "generalist (default policy, --preset retry)"
parkbench_trained=(--planner rl --policy models/ppo_cl_chunk_demo/policy.pbck)
run rl_parkbench_greedy "${parkbench_trained[@]}" --label "ParkBench-trained policy (greedy)"
run rl_parkbench_retry "${parkbench_trained[@]}" --preset retry \
  --label "ParkBench-trained policy (--preset retry)"
