#!/usr/bin/env bash
# The PPO check of docs/ppo_check.md: our PPO with the RL Zoo's hyper-parameters on CartPole-v1
# and Acrobot-v1, 5 seeds each, one after the other (niced), then the learning curves and the
# table rows.
#   experiments/ppo_check/train.sh [OUT_DIR]        (default runs/ppo_check; needs build/bin)
# Writes OUT_DIR/<env>_s<seed>/{config.json,progress.csv,summary.json}, OUT_DIR/<env>_s<seed>.time
# (/usr/bin/time: wall, user, sys seconds), then docs/img/ppo_check_<env>.svg and the table with
# scripts/results.sh ppo_check OUT_DIR. The configs are configs/cartpole.json and
# configs/acrobot.json (parkbench_ppo_check --env).
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-runs/ppo_check}
mkdir -p "$out" docs/img
for env in cartpole acrobot; do
  for seed in 0 1 2 3 4; do
    run="$out/${env}_s${seed}"
    /usr/bin/time -f "%e %U %S" -o "$run.time" \
      nice -n 10 build/bin/parkbench_ppo_check --env "$env" --out "$run" --seed "$seed" > "$run.log" 2>&1
  done
done
scripts/results.sh ppo_check "$out"
