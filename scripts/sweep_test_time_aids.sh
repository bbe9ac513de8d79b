#!/usr/bin/env bash
# The settings sweep of docs/results.md, "Test-time aids": the shipped policy on the logged
# starts under each combination of safety shield, goal shot and sampled rollouts, one thread,
# one markdown row per setting (success, then means over the successes).
#   scripts/sweep_test_time_aids.sh [POLICY] [SCENARIO_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
policy=${1:-models/ppo_cl_chunk_demo/policy.pbck}
scenarios=${2:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
out=${3:-out/sweep}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_eval >/dev/null
mkdir -p "$out"
shot=goal_shot=true
settings=(
  "greedy (the paper's planner)|"
  "shield, crash check|shield=true"
  "shield + look-ahead 1 + loop guard (--preset shielded)|shield=true,shield_lookahead=1,shield_avoid_revisits=true"
  "goal shot alone|$shot"
  "shield + goal shot, at most 0 pivots|shield=true,$shot,goal_shot_max_pivots=0"
  "shield + goal shot, at most 1 pivot (--preset shielded_shot)|shield=true,$shot"
  "shield + goal shot, at most 2 pivots|shield=true,$shot,goal_shot_max_pivots=2"
  "shield + goal shot, at most 3 pivots|shield=true,$shot,goal_shot_max_pivots=3"
  "shield + goal shot, radius 8 m|shield=true,$shot,goal_shot_radius_m=8"
  "shield + goal shot, 2 steering levels, 16 candidates|shield=true,$shot,goal_shot_steer_levels=2,goal_shot_candidates=16"
  "shield + goal shot, margin 0.1 m|shield=true,$shot,goal_shot_margin_m=0.1"
  "shield + goal shot, margin 0.2 m|shield=true,$shot,goal_shot_margin_m=0.2"
  "shielded preset + goal shot|shield=true,shield_lookahead=1,shield_avoid_revisits=true,$shot"
  "shielded_shot + best of 2 (T 0.5)|shield=true,$shot,rollouts=2,sample_temperature=0.5"
  "shielded_shot + best of 4 (T 0.5)|shield=true,$shot,rollouts=4,sample_temperature=0.5"
  "shielded_shot + best of 8 (T 0.5)|shield=true,$shot,rollouts=8,sample_temperature=0.5"
  "shielded_shot; where it fails, first success of 7 samples (T 0.5)|shield=true,$shot,rollouts=8,sample_temperature=0.5,rollout_selection=first_success"
  "shielded_shot; where it fails, best of 3 samples (T 0.5)|shield=true,$shot,rollouts=4,sample_temperature=0.5,rollout_selection=best_if_greedy_fails"
  "shielded_shot; where it fails, best of 7 samples (T 0.5), greedy loops run on|shield=true,$shot,rollouts=8,sample_temperature=0.5,rollout_selection=best_if_greedy_fails"
  "shielded_shot; where it fails, best of 7 samples (T 0.5), greedy loops stopped (--preset retry)|shield=true,$shot,rollouts=8,sample_temperature=0.5,rollout_selection=best_if_greedy_fails,stop_greedy_loops=true"
  "shielded_shot; where it fails, best of 15 samples (T 0.5)|shield=true,$shot,rollouts=16,sample_temperature=0.5,rollout_selection=best_if_greedy_fails"
  "shielded_shot; where it fails, best of 7 samples (T 1.0)|shield=true,$shot,rollouts=8,sample_temperature=1.0,rollout_selection=best_if_greedy_fails"
)
echo "| setting | success | time (ms) | distance (m) | pivots |"
echo "|---|---:|---:|---:|---:|"
i=0
for entry in "${settings[@]}"; do
  label=${entry%%|*}
  set=${entry#*|}
  json="$out/setting_$i.json"
  build/bin/parkbench_eval --planner rl --policy "$policy" --scenarios "$scenarios" --threads 1 \
    ${set:+--set "$set"} --json "$json" >/dev/null
  python3 - "$json" "$label" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
t, d, p = (s.get(k) for k in ("mean_time_s", "mean_distance_m", "mean_pivots"))
fmt = lambda v, f: "-" if v is None or s["successes"] == 0 else f.format(v)
print(f'| {sys.argv[2]} | {s["successes"]}/{s["n"]} | {fmt(t and t * 1000, "{:.1f}")} | '
      f'{fmt(d, "{:.1f}")} | {fmt(p, "{:.2f}")} |')
PY
  i=$((i + 1))
done
