#!/usr/bin/env bash
# Trains (or resumes) the shipped policy: PPO + curriculum + chunking (h = 4), with the
# curriculum's start poses taken along demonstrations of the primitive A* expert, a
# behaviour-cloning warm start and a behaviour-cloning term in PPO (docs/training.md,
# "Demonstrations"). One command, resumable:
#   scripts/train_parkbench_demo.sh [RUN_DIR] [SCENARIO_DIR]
# Defaults: runs/ppo_cl_chunk_demo and ../shared/parkbench/rear_in. Steps:
#   1. runs/demos.json: parkbench_demos from every logged start plus 8 perturbed starts per
#      scenario (deterministic, ~13 min on 2 cores; skipped when the file exists);
#   2. a fresh RUN_DIR starts from the checkpoint committed in models/ppo_cl_chunk_demo/ when there
#      is one, else behaviour-clones 150 epochs and starts PPO;
#   3. PPO until the config's total_env_steps; Ctrl-C / SIGTERM checkpoint, rerun to resume.
# A second terminal can run scripts/watch_checkpoints.sh RUN_DIR to score checkpoints on the
# logged starts as they appear.
set -euo pipefail
cd "$(dirname "$0")/.."
run_dir=${1:-runs/ppo_cl_chunk_demo}
scenarios=${2:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
config=models/ppo_cl_chunk_demo/train_config.json
demos=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['demonstrations'])" "$config")
scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_train parkbench_demos parkbench_eval
if [ ! -f "$demos" ]; then
  mkdir -p "$(dirname "$demos")"
  build/bin/parkbench_demos --scenarios "$scenarios" --config "$config" --extra 8 --seed 1 \
    --threads "$(nproc)" --out "$demos"
fi
if [ ! -d "$run_dir/checkpoints" ] && ls models/ppo_cl_chunk_demo/checkpoints/*.pbck >/dev/null 2>&1; then
  mkdir -p "$run_dir"
  cp -r models/ppo_cl_chunk_demo/checkpoints models/ppo_cl_chunk_demo/progress.csv "$run_dir"/
fi
# The cloning's epochs and step size (the config's expert section; a resume passes the same).
cloning=(--set expert/bc_epochs=150,expert/bc_learning_rate=1e-3)
if [ -d "$run_dir/checkpoints" ] && ls "$run_dir"/checkpoints/*.pbck >/dev/null 2>&1; then
  exec build/bin/parkbench_train --scenarios "$scenarios" --config "$config" --out "$run_dir" \
    "${cloning[@]}" --resume
fi
exec build/bin/parkbench_train --scenarios "$scenarios" --config "$config" --out "$run_dir" \
  --demos "$demos" "${cloning[@]}"
