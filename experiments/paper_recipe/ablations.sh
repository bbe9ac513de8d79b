#!/usr/bin/env bash
# The paper's recipe on ParkBench with one design choice changed at a time, at
# an equal budget (20 M primitive steps, seed 1, one thread), then the greedy success of each
# run's last checkpoint (or its policy.pbck, as in the committed runs) from 500 spawns of each
# curriculum stage and from the 51 logged starts (parkbench_eval --sweep
# configs/sweeps/curriculum_stages.json, into NAME/eval.json).
#   experiments/paper_recipe/ablations.sh train [NAME ...]   # default: every config, in order
#   experiments/paper_recipe/ablations.sh eval  [NAME ...]
#   python3 experiments/paper_recipe/ablations_table.py   # the table of docs/ppo_check.md
# Configs: experiments/paper_recipe/ablations/NAME.json: `recipe` is the recipe itself
# (experiments/paper_recipe/config.json at this budget), every other one adds one change.
# Runs: $RUN_ROOT/NAME (default runs/paper_recipe_ablations), resumed when a checkpoint exists.
# The committed runs (experiments/paper_recipe/ablations/runs/NAME: policy and progress) are
# evaluated without training once copied: cp -r experiments/paper_recipe/ablations/runs/. RUN_ROOT/
# Two workers may share the list: each claims a run with an atomic mkdir of NAME.claim (released
# on exit, also by Ctrl-C); a finished run leaves NAME.done.
# BIN (default build/bin) picks the binaries, CORE=N pins a worker with taskset.
set -euo pipefail
cd "$(dirname "$0")/../.."
mode=${1:?usage: $0 train|eval [NAME ...]}
shift
root=${RUN_ROOT:-runs/paper_recipe_ablations}
scenarios=${PARKBENCH_DATA:-../shared/parkbench/rear_in}
bin=${BIN:-build/bin}
pin=()
[[ -n ${CORE:-} ]] && pin=(taskset -c "$CORE")
names=("$@")
if [[ ${#names[@]} -eq 0 ]]; then
  names=(recipe sectors range_20m charge_remaining_time gamma_0.99 value_clip_0.2 network_2x
         promote_at_0.6 headings_half)
fi
mkdir -p "$root"

last_checkpoint() { ls "$1"/checkpoints/update_*.pbck 2>/dev/null | sort | tail -n 1; }
# The policy a run is judged by: its last checkpoint, else its exported policy (a committed run).
final_policy() {
  local checkpoint
  checkpoint=$(last_checkpoint "$1")
  [[ -z $checkpoint && -f $1/policy.pbck ]] && checkpoint=$1/policy.pbck
  echo "$checkpoint"
}

case $mode in
train)
  for name in "${names[@]}"; do
    config=experiments/paper_recipe/ablations/$name.json
    [[ -f $config ]] || { echo "no config $config" >&2; exit 1; }
    [[ -e $root/$name.done ]] && continue
    mkdir "$root/$name.claim" 2>/dev/null || continue # another worker has it
    trap 'rmdir "$root/$name.claim"' EXIT
    resume=()
    [[ -n $(last_checkpoint "$root/$name") ]] && resume=(--resume)
    "${pin[@]}" "$bin/parkbench_train" --scenarios "$scenarios" --config "$config" \
      --out "$root/$name" --seed 1 "${resume[@]}" >>"$root/$name.log" 2>&1
    # parkbench_train exits 0 when stopped by a signal too; only its "done" line marks the end
    tail -n 1 "$root/$name.log" | grep -q '] info done after' && touch "$root/$name.done"
    rmdir "$root/$name.claim"
    trap - EXIT
  done
  ;;
eval)
  for name in "${names[@]}"; do
    checkpoint=$(final_policy "$root/$name")
    [[ -n $checkpoint ]] || { echo "$name: no checkpoint and no policy.pbck" >&2; continue; }
    "${pin[@]}" "$bin/parkbench_eval" --planner rl --policy "$checkpoint" \
      --scenarios "$scenarios" --threads 1 --sweep configs/sweeps/curriculum_stages.json \
      --spawns 500 --seed 7 --json "$root/$name/eval.json" >"$root/$name/eval.log" 2>&1
    echo "$name: $checkpoint evaluated into $root/$name/eval.json"
  done
  ;;
*)
  echo "usage: $0 train|eval [NAME ...]" >&2
  exit 1
  ;;
esac
