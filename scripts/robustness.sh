#!/usr/bin/env bash
# The robustness table of docs/results.md: the shipped policy under each RL preset, planning in
# a perturbed scene and judged in the true one, 3 seeds per perturbation, one thread
# (configs/sweeps/robustness.json). One markdown row per perturbation, one column per preset
# (and retry with a 0.2 m goal-shot margin): the successes of each seed and the overall rate;
# OUT_DIR/robustness.json has every run's report.
#   scripts/robustness.sh [POLICY] [SCENARIO_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
policy=${1:-models/ppo_cl_chunk_demo/policy.pbck}
scenarios=${2:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
out=${3:-out/robustness}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_eval >/dev/null
mkdir -p "$out"
build/bin/parkbench_eval --planner rl --policy "$policy" --scenarios "$scenarios" --threads 1 \
  --sweep configs/sweeps/robustness.json --json "$out/robustness.json"
