#!/usr/bin/env bash
# Evaluates a training run's checkpoints on the logged starts while it trains, and keeps the best.
#   scripts/watch_checkpoints.sh RUN_DIR [SCENARIO_DIR] [PERIOD_S]
# Every PERIOD_S seconds (default 120) the newest checkpoint of RUN_DIR/checkpoints is planned on
# every scenario with parkbench_eval (1 thread); one row per checkpoint goes to
# RUN_DIR/logged_starts.csv (update, successes, cases, success_rate, mean distance, mean pivots;
# `parkbench_curve RUN_DIR/logged_starts.csv --x updates` draws it), and the best one
# so far (most successes, then fewest pivots) is copied to RUN_DIR/best.pbck. Stops when the
# trainer's process has been gone for two periods (a resume restarts it) and its last checkpoint
# was evaluated.
set -euo pipefail
cd "$(dirname "$0")/.."
run_dir=${1:?usage: scripts/watch_checkpoints.sh RUN_DIR [SCENARIO_DIR] [PERIOD_S]}
scenarios=${2:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
period=${3:-120}
csv="$run_dir/logged_starts.csv"
[ -f "$csv" ] || echo "update,successes,cases,success_rate,distance_m,pivots" > "$csv"
best=-1
best_pivots=1e9
if [ -f "$run_dir/best.txt" ]; then read -r best best_pivots < "$run_dir/best.txt"; fi
last=""
absent=0
while true; do
  latest=$(ls "$run_dir"/checkpoints/*.pbck 2>/dev/null | sort | tail -1 || true)
  if [ -n "$latest" ] && [ "$latest" != "$last" ]; then
    snap=$(mktemp "$run_dir/.eval_XXXXXX.pbck")
    cp "$latest" "$snap"  # the trainer may delete it while we read
    update=$(basename "$latest" .pbck | sed 's/update_0*//')
    json=$(mktemp)
    if build/bin/parkbench_eval --planner rl --policy "$snap" --scenarios "$scenarios" \
         --threads 1 --json "$json" >/dev/null 2>&1; then
      row=$(python3 - "$json" "$update" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
d, p = s.get("mean_distance_m") or 0.0, s.get("mean_pivots") or 0.0
print(f'{sys.argv[2]},{s["successes"]},{s["n"]},{s["successes"] / s["n"]:.4f},{d:.2f},{p:.2f}')
PY
)
      echo "$row" >> "$csv"
      echo "$(date +%H:%M:%S) $row"
      successes=$(echo "$row" | cut -d, -f2)
      pivots=$(echo "$row" | cut -d, -f6)
      if [ "$successes" -gt "$best" ] || { [ "$successes" -eq "$best" ] &&
           python3 -c "import sys; sys.exit(0 if $pivots < $best_pivots else 1)"; }; then
        best=$successes
        best_pivots=$pivots
        mv "$snap" "$run_dir/best.pbck"
        echo "$best $best_pivots" > "$run_dir/best.txt"
        echo "  new best: update $update, $successes successes"
      fi
    fi
    rm -f "$snap" "$json"
    last=$latest
  fi
  if pgrep -f "parkbench_train.*--out $run_dir" >/dev/null; then
    absent=0
  else
    absent=$((absent + 1))
    if [ "$absent" -ge 2 ] && [ "$latest" = "$last" ]; then break; fi
  fi
  sleep "$period"
done
