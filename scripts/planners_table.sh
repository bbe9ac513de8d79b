#!/usr/bin/env bash
# The planner table of docs/results.md ("Every planner on every set, 1 s and 10 s"): every planner
# of the registry and both policies on every set of the generalisation suite, and on TPCAP with
# the TPCAP car, at 1 s and 10 s, one case at a time. One parkbench_eval --json file per run under
# OUT_DIR, named as scripts/planner_table.py reads them; then that script prints the table.
#   scripts/planners_table.sh [run|table] [OUT_DIR]        (default: run, out/planner_table)
# ONLY=REGEX   only the runs whose file name matches (e.g. '^genset_ompl_bitstar_s3\.b10').
# CORE=N       pin every run to core N (taskset), so two invocations can share a 2-core machine.
# A run whose file exists is skipped, so the table grows run by run (more seeds, a new row).
# Needs a Release build with OMPL (libompl-dev) for the ompl_* rows; the data of ../shared.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-run}
out=${2:-out/planner_table}
mkdir -p "$out"
if [ "$mode" = table ]; then
  exec python3 scripts/planner_table.py "$out"
fi
[ "$mode" = run ] || { echo "usage: $0 [run|table] [OUT_DIR]" >&2; exit 2; }

cmake --build build --target parkbench_eval parkbench_generate >/dev/null
eval_bin=build/bin/parkbench_eval
pin=()
[ -n "${CORE:-}" ] && pin=(taskset -c "$CORE")
abs_out=$(cd "$out" && pwd)

# The suite's generated test sets, written once (default level, test seed 2,000,000), and the
# suites over them: all sets; the folder sets; the generated sets.
for family in rear_in head_in parallel angled; do
  [ -d "$out/sets/gen_$family" ] ||
    build/bin/parkbench_generate --family "$family" --seed 2000000 --n 50 \
      --out "$out/sets/gen_$family" >"$out/gen_$family.log" 2>&1
done
set_entry() { printf '  {"name": "%s", "folder": "%s"}' "$1" "$2"; }
write_suite() {  # NAME FILE SET...
  local name=$1 file=$2 first=1
  shift 2
  {
    printf '{"suite": "%s", "description": "scripts/planners_table.sh", "sets": [\n' "$name"
    for s in "$@"; do
      [ $first = 1 ] || printf ',\n'
      first=0
      case $s in
        parkbench) set_entry parkbench "$(cd ../shared/parkbench/rear_in && pwd)" ;;
        tpcap) set_entry tpcap "$(cd ../shared/tpcap && pwd)" ;;
        bundled) set_entry bundled "$(pwd)/scenarios" ;;
        *) set_entry "$s" "$abs_out/sets/$s" ;;
      esac
    done
    printf '\n]}\n'
  } >"$file"
}
generated=(gen_rear_in gen_head_in gen_parallel gen_angled)
write_suite generalisation_cached "$out/suite.json" parkbench "${generated[@]}" tpcap bundled
write_suite generalisation_small "$out/suite_small.json" parkbench tpcap bundled
write_suite generalisation_generated "$out/suite_generated.json" "${generated[@]}"

run() {  # FILE_STEM SUITE|tpcapcar BUDGET EVAL_ARGS...
  local stem=$1 where=$2 budget=$3
  shift 3
  local json="$out/$stem.b$budget.json"
  [[ -n "${ONLY:-}" && ! "$(basename "$json")" =~ $ONLY ]] && return 0
  [ -f "$json" ] && return 0
  # The generated sets at 10 s may have run as two halves, one per core (gena_, genb_).
  if [[ $stem == genset_* ]] && [ -f "$out/gena_${stem#genset_}.b$budget.json" ] &&
    [ -f "$out/genb_${stem#genset_}.b$budget.json" ]; then
    return 0
  fi
  local input=(--suite "$out/$where")
  [ "$where" = tpcapcar ] && input=(--scenarios ../shared/tpcap --vehicle tpcap)
  echo "$(date +%T) $stem.b$budget" >&2
  "${pin[@]}" "$eval_bin" "${input[@]}" --threads 1 --time-budget "$budget" "$@" \
    --json "$json.tmp" >"$out/$stem.b$budget.log" 2>&1 &&
    mv "$json.tmp" "$json" || echo "failed: $stem.b$budget (see $out/$stem.b$budget.log)" >&2
}

policy_old=models/ppo_cl_chunk_demo/policy.pbck
for budget in 1 10; do
  run hybrid_default suite.json $budget --planner hybrid_astar
  run hybrid_paper suite.json $budget --planner hybrid_astar --preset paper
  run hybrid_paper_new suite.json $budget --planner hybrid_astar --preset paper_new
  run primitive_astar suite.json $budget --planner primitive_astar
  run gen_rl_greedy suite.json $budget --planner rl
  run gen_rl_shielded_shot suite.json $budget --planner rl --preset shielded_shot
  run gen_rl_retry suite.json $budget --planner rl --preset retry
  run rl_greedy suite.json $budget --planner rl --policy $policy_old
  run rl_shielded_shot suite.json $budget --planner rl --policy $policy_old --preset shielded_shot
  run rl_retry suite.json $budget --planner rl --policy $policy_old --preset retry
  for row in hybrid_default hybrid_paper primitive_astar; do
    preset=()
    [ $row = hybrid_paper ] && preset=(--preset paper)
    planner=hybrid_astar
    [ $row = primitive_astar ] && planner=primitive_astar
    run tpcapcar_$row tpcapcar $budget --planner $planner "${preset[@]}"
  done
  for seed in 1 2 3; do
    run ompl_rrtconnect_s$seed suite.json $budget --planner ompl_rrtconnect --seed $seed
    run tpcapcar_ompl_rrtconnect_s$seed tpcapcar $budget --planner ompl_rrtconnect --seed $seed
    for planner in ompl_rrtstar ompl_bitstar; do
      if [ $budget = 1 ]; then
        run ${planner}_s$seed suite.json 1 --planner $planner --seed $seed
      else  # the anytime planners use the whole budget: the two halves run as separate files
        run small_${planner}_s$seed suite_small.json 10 --planner $planner --seed $seed
        run genset_${planner}_s$seed suite_generated.json 10 --planner $planner --seed $seed
      fi
    done
  done
done
python3 scripts/planner_table.py "$out"
