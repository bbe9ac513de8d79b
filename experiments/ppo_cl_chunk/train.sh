#!/usr/bin/env bash
# Trains (or resumes) the paper's PPO + curriculum + chunking policy on ParkBench in the
# background-friendly way: checkpoints every 20 updates, resumable with the same command.
#   experiments/ppo_cl_chunk/train.sh [RUN_DIR] [SCENARIO_DIR]
# Defaults: runs/ppo_cl_chunk and $PARKBENCH_DATA, else ../shared/parkbench/rear_in. A new RUN_DIR
# starts from scratch (the committed run keeps its final policy, not its resume checkpoints); an
# interrupted run (Ctrl-C, SIGTERM, a session ending) continues from its latest checkpoint when
# started again.
set -euo pipefail
cd "$(dirname "$0")/../.."
run_dir=${1:-runs/ppo_cl_chunk}
scenarios=${2:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
config=experiments/ppo_cl_chunk/config.json
scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_train
resume=()
ls "$run_dir"/checkpoints/*.pbck >/dev/null 2>&1 && resume=(--resume)
exec build/bin/parkbench_train --scenarios "$scenarios" --config "$config" --out "$run_dir" \
  --seed 1 "${resume[@]}"
