#!/usr/bin/env bash
# Evaluates a training run's checkpoints on the logged starts while it trains, and keeps the best.
#   scripts/watch_checkpoints.sh RUN_DIR [SCENARIO_DIR] [PERIOD_S]
# Every PERIOD_S seconds (default 120) the newest checkpoint of RUN_DIR/checkpoints is planned on
# every scenario (1 thread); one row per checkpoint goes to RUN_DIR/logged_starts.csv (update,
# successes, cases, success_rate, mean distance, mean pivots; `parkbench_curve
# RUN_DIR/logged_starts.csv --x updates` draws it), and the best one so far (most successes, then
# fewest pivots) is copied to RUN_DIR/best.pbck. Stops when the trainer's process has been gone
# for two periods (a resume restarts it) and its last checkpoint was evaluated. All of it is
# parkbench_eval --watch.
set -euo pipefail
cd "$(dirname "$0")/.."
run_dir=${1:?usage: scripts/watch_checkpoints.sh RUN_DIR [SCENARIO_DIR] [PERIOD_S]}
scenarios=${2:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
build/bin/parkbench_eval --planner rl --watch "$run_dir" --period "${3:-120}" \
  --scenarios "$scenarios" --threads 1
