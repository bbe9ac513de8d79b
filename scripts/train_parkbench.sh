#!/usr/bin/env bash
# Trains (or resumes) the paper's PPO + curriculum + chunking policy on ParkBench in the
# background-friendly way: checkpoints every 20 updates, resumable with the same command.
#   scripts/train_parkbench.sh [RUN_DIR] [SCENARIO_DIR]
# Defaults: runs/ppo_cl_chunk and ../shared/parkbench/rear_in. An interrupted run (Ctrl-C,
# SIGTERM, a session ending) continues from its latest checkpoint when started again.
set -euo pipefail
cd "$(dirname "$0")/.."
run_dir=${1:-runs/ppo_cl_chunk}
scenarios=${2:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
config=experiments/ppo_cl_chunk/config.json
scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_train
# A fresh run dir starts from the checkpoint committed in models/ (so training goes on across
# machines and sessions) when there is one.
if [ ! -d "$run_dir/checkpoints" ] && ls experiments/ppo_cl_chunk/checkpoints/*.pbck >/dev/null 2>&1; then
  mkdir -p "$run_dir"
  cp -r experiments/ppo_cl_chunk/checkpoints experiments/ppo_cl_chunk/progress.csv "$run_dir"/
fi
resume=()
[ -d "$run_dir/checkpoints" ] && ls "$run_dir"/checkpoints/*.pbck >/dev/null 2>&1 && resume=(--resume)
exec build/bin/parkbench_train --scenarios "$scenarios" --config "$config" --out "$run_dir" \
  --seed 1 "${resume[@]}"
