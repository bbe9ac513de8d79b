#!/usr/bin/env bash
# The "From curriculum starts" table of docs/results.md: the shipped policy under each RL preset
# from 200 starts spawned as the paper's rollout-curriculum stage K (scenes drawn uniformly,
# seed 1; parkbench_eval --spawn-stage K --spawns 200), one thread, one row per stage.
#   scripts/spawn_stages.sh [POLICY] [SCENARIO_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
policy=${1:-models/ppo_cl_chunk_demo/policy.pbck}
scenarios=${2:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
out=${3:-out/spawn_stages}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_eval >/dev/null
mkdir -p "$out"
presets=(greedy shielded shielded_shot retry)
header="| start |"
for preset in "${presets[@]}"; do header="$header $preset |"; done
echo "$header"
echo "|---|$(printf -- '---:|%.0s' "${presets[@]}")"
for stage in 1 3 5 7; do
  row="| stage $stage |"
  for preset in "${presets[@]}"; do
    json="$out/${preset}_stage$stage.json"
    build/bin/parkbench_eval --planner rl --preset "$preset" --policy "$policy" \
      --scenarios "$scenarios" --threads 1 --spawn-stage "$stage" --spawns 200 --json "$json" \
      >/dev/null
    row="$row $(python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(f'{100*s[\"success_rate\"]:.1f} % |')" "$json")"
  done
  echo "$row"
done
