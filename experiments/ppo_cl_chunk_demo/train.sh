#!/usr/bin/env bash
# Trains (or resumes) the shipped ParkBench-trained policy: PPO + curriculum + chunking (h = 4),
# with the curriculum's start poses taken along demonstrations of the primitive A* expert, a
# behaviour-cloning warm start and a behaviour-cloning term in PPO (docs/training.md,
# "Demonstrations"). One command, resumable:
#   experiments/ppo_cl_chunk_demo/train.sh [RUN_DIR] [SCENARIO_DIR]
# Defaults: runs/ppo_cl_chunk_demo and $PARKBENCH_DATA, else ../shared/parkbench/rear_in. Steps:
#   1. RUN_DIR.demonstrations.json (beside the run folder: parkbench_train refuses an input
#      inside its --out): parkbench_demos from every logged start plus 8 perturbed starts per
#      scenario (deterministic, ~13 min on 2 cores; skipped when the file exists);
#   2. a new RUN_DIR behaviour-clones 150 epochs and starts PPO (the committed run keeps its final
#      policy, not its resume checkpoints, so every new run starts from scratch);
#   3. PPO until the config's total_env_steps; Ctrl-C / SIGTERM checkpoint, rerun to resume.
# The config's "demonstrations" key is set to that file. A second terminal can
# score the checkpoints on the logged starts as they appear, keeping the best in RUN_DIR/best.pbck:
#   build/bin/parkbench_eval --planner rl --watch RUN_DIR --period 120 --scenarios SCENARIO_DIR \
#     --threads 1
set -euo pipefail
cd "$(dirname "$0")/../.."
run_dir=${1:-runs/ppo_cl_chunk_demo}
scenarios=${2:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
config=experiments/ppo_cl_chunk_demo/config.json
demos=${run_dir%/}.demonstrations.json
scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_train parkbench_demos parkbench_eval
if [ ! -f "$demos" ]; then
  mkdir -p "$(dirname "$demos")"
  build/bin/parkbench_demos --scenarios "$scenarios" --config "$config" --extra 8 --seed 1 \
    --threads "$(nproc)" --out "$demos"
fi
train=(build/bin/parkbench_train --scenarios "$scenarios" --config "$config" --out "$run_dir"
  --set "demonstrations=\"$demos\",expert/bc_epochs=150,expert/bc_learning_rate=1e-3")
if ls "$run_dir"/checkpoints/*.pbck >/dev/null 2>&1; then
  exec "${train[@]}" --resume
fi
exec "${train[@]}" --demos "$demos"
