#!/usr/bin/env bash
# Curves and table rows of docs/ppo_check.md from the run folders of scripts/ppo_check.sh.
#   scripts/ppo_check_report.sh OUT_DIR
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/ppo_check_report.sh OUT_DIR}
declare -A zoo=([cartpole]=500 [acrobot]=-73.5)
declare -A target=([cartpole]=475 [acrobot]=-100)
declare -A title=([cartpole]="CartPole-v1" [acrobot]="Acrobot-v1")
# One number of a summary.json (nlohmann's 2-space layout: one key per line).
field() { sed -n "s/^ *\"$2\": \([^,]*\),\{0,1\}$/\1/p" "$1"; }
for env in cartpole acrobot; do
  csvs=()
  for seed in 0 1 2 3 4; do csvs+=("$out/${env}_s${seed}/progress.csv=seed $seed"); done
  build/bin/parkbench_curve "${csvs[@]}" --column eval_mean_return \
    --title "${title[$env]}: our PPO, RL Zoo hyper-parameters (greedy evaluation, 20 episodes)" \
    --y-label "mean evaluation return" --reference "${zoo[$env]}=RL Zoo PPO (${zoo[$env]})" \
    -o "docs/img/ppo_check_${env}.svg" > /dev/null
  echo "| ${title[$env]} | seed | env steps | eval mean +- std (20 ep.) | >= ${target[$env]} | wall s | CPU s (user+sys) |"
  echo "|---|---|---|---|---|---|---|"
  hits=0
  for seed in 0 1 2 3 4; do
    s="$out/${env}_s${seed}/summary.json"
    read -r wall user sys < "$out/${env}_s${seed}.time"
    mean=$(field "$s" eval_mean_return)
    ok=$(awk -v m="$mean" -v t="${target[$env]}" 'BEGIN { print (m >= t) ? "yes" : "no" }')
    [ "$ok" = yes ] && hits=$((hits + 1))
    printf "| | %s | %s | %.1f +- %.1f | %s | %s | %.1f |\n" "$seed" "$(field "$s" steps)" \
      "$mean" "$(field "$s" eval_std_return)" "$ok" "$wall" "$(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }')"
  done
  echo "| | **$hits of 5** | | | | | |"
  echo
done
