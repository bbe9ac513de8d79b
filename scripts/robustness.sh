#!/usr/bin/env bash
# The robustness table of docs/results.md: the shipped policy under each RL preset, planning in
# a perturbed scene and judged in the true one, 3 seeds per perturbation (parkbench_eval
# --repeat 3), one thread. One markdown row per perturbation, one column per preset (and retry
# with a 0.2 m goal-shot margin): the successes of each seed and the overall rate.
#   scripts/robustness.sh [POLICY] [SCENARIO_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
policy=${1:-models/ppo_cl_chunk_demo/policy.pbck}
scenarios=${2:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
out=${3:-out/robustness}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_eval >/dev/null
mkdir -p "$out"
columns=("greedy|greedy|" "shielded|shielded|" "shielded_shot|shielded_shot|" "retry|retry|"
  "retry, shot margin 0.2 m|retry|goal_shot_margin_m=0.2")
perturbations=(
  "none|"
  "start ±0.3 m in x and y, ±5°|--perturb-start 0.3,5"
  "obstacle points + N(0, 0.05²) m per axis|--point-noise 0.05"
  "half of the obstacle points dropped|--keep-points 0.5"
)
header="| perturbation | flags |"
for column in "${columns[@]}"; do header="$header ${column%%|*} |"; done
echo "$header"
echo "|---|---|$(printf -- '---:|%.0s' "${columns[@]}")"
i=0
for entry in "${perturbations[@]}"; do
  label=${entry%%|*}
  flags=${entry#*|}
  row="| $label | ${flags:+\`$flags\`} |"
  c=0
  for column in "${columns[@]}"; do
    rest=${column#*|}
    preset=${rest%%|*}
    set=${rest#*|}
    json="$out/column${c}_$i.json"
    c=$((c + 1))
    # shellcheck disable=SC2086  # flags is a list of words
    build/bin/parkbench_eval --planner rl --preset "$preset" ${set:+--set "$set"} \
      --policy "$policy" --scenarios "$scenarios" --threads 1 ${flags:+$flags --repeat 3} \
      --json "$json" >/dev/null
    row="$row $(python3 - "$json" "${flags:+3}" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
seeds = int(sys.argv[2] or 1)
per = len(s["cases"]) // seeds
counts = [sum(c["success"] for c in s["cases"][k * per:(k + 1) * per]) for k in range(seeds)]
print(f'{", ".join(map(str, counts))} of {per} ({100 * sum(counts) / len(s["cases"]):.1f} %) |')
PY
)"
  done
  echo "$row"
  i=$((i + 1))
done
