#!/usr/bin/env bash
# Trains the ablations of docs/results.md one after the other, each resumable:
#   experiments/ablations/train.sh [RUN_ROOT] [SCENARIO_DIR]
# ppo (no curriculum, no chunking), ppo_cl (curriculum, no chunking), ppo_cl_repeat
# (curriculum, h = 4 repeated-action chunks); configs in experiments/ablations/NAME/config.json,
# same env, network and PPO settings as experiments/ppo_cl_chunk. Run dirs: RUN_ROOT/NAME (default
# runs/ablations); scenarios: SCENARIO_DIR, else $PARKBENCH_DATA, else ../shared/parkbench/rear_in.
# The demonstration-curriculum ablations: experiments/ablations/train_demo.sh.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=${1:-runs/ablations}
scenarios=${2:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_train
for name in ppo ppo_cl ppo_cl_repeat; do
  run_dir=$root/$name
  resume=()
  ls "$run_dir"/checkpoints/*.pbck >/dev/null 2>&1 && resume=(--resume)
  build/bin/parkbench_train --scenarios "$scenarios" \
    --config "experiments/ablations/$name/config.json" --out "$run_dir" --seed 1 "${resume[@]}"
done
