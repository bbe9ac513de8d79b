#!/usr/bin/env bash
# The settings sweep of docs/results.md, "Test-time aids": the shipped policy on the logged
# starts under each combination of safety shield, goal shot and sampled rollouts
# (configs/sweeps/test_time_aids.json), one thread, one markdown row per setting (success, then
# means over the successes); OUT_DIR/sweep.json has every setting's report.
#   scripts/sweep_test_time_aids.sh [POLICY] [SCENARIO_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
policy=${1:-models/ppo_cl_chunk_demo/policy.pbck}
scenarios=${2:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
out=${3:-out/sweep}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_eval >/dev/null
mkdir -p "$out"
build/bin/parkbench_eval --planner rl --policy "$policy" --scenarios "$scenarios" --threads 1 \
  --sweep configs/sweeps/test_time_aids.json --json "$out/sweep.json"
