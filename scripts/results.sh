#!/usr/bin/env bash
# Remakes the measured tables, plots and galleries of docs/, one subcommand each:
#
#   scripts/results.sh TABLE [ARGS...]      scripts/results.sh --help   (this list)
#
#   TABLE [ARGS]                                 the doc page it feeds: what it measures
#   paper [SCENARIO_DIR] [OUT_DIR]               docs/results.md, main table: every row
#       (Hybrid A* presets paper and paper_new, the primitive A* expert, the ParkBench-trained
#       policy greedy and with the test-time aids, its behaviour-cloning start, the rollout-
#       curriculum runs of experiments/, rl_search), then the paper's rows; OUT_DIR out/table
#   planners [run|table] [OUT_DIR]               docs/results.md, "Every planner on every set,
#       1 s and 10 s": every planner and both policies on the suite's sets and on TPCAP with the
#       TPCAP car, one case at a time, one report per run in OUT_DIR (out/planner_table; a run
#       whose file exists is skipped), then scripts/tables.py planners; `table` only prints it.
#       ONLY=REGEX runs only the matching file names, CORE=N pins the runs to core N (taskset).
#       Needs OMPL (libompl-dev) for the ompl_* rows
#   suite [OUT_DIR] [THREADS]                    docs/suite.md: Hybrid A*, the expert and both
#       policies (greedy, --preset retry) on the generalisation suite, 10 s per case;
#       OUT_DIR out/suite
#   robustness [POLICY] [SCENARIO_DIR] [OUT_DIR] docs/results.md, robustness: the policy under
#       each preset in perturbed scenes, judged in the true ones (configs/sweeps/robustness.json);
#       OUT_DIR out/robustness
#   spawn_stages [POLICY] [SCENARIO_DIR] [OUT_DIR]  docs/results.md, "From curriculum starts":
#       each preset from 200 starts of curriculum stages 1, 3, 5, 7; OUT_DIR out/spawn_stages
#   test_time_aids [POLICY] [SCENARIO_DIR] [OUT_DIR]  docs/results.md, "Test-time aids": every
#       combination of shield, goal shot and sampled rollouts (configs/sweeps/test_time_aids.json);
#       OUT_DIR out/sweep
#   gallery [POLICY] [SCENARIO_DIR]              docs/gallery/: the policy's (greedy, retry) and
#       Hybrid A*'s paths on every ParkBench scene, two attention maps, README.md
#   generated_gallery                            docs/gallery/generated/: 12 generated scenes
#       (each family at easy, medium, hard; validation seed 1000000) with Hybrid A*'s paths
#   generator [THREADS] [N]                      docs/generator.md: ParkBench against generated
#       rear-in sets (docs/generator/measure*.md, .svg), and the solvability check's discard
#       rates per family and level, N scenes each (docs/generator/discard_rates.md)
#   real_lot [THREADS] [N]                       docs/generator.md, "Real car parks": scene
#       measures of ParkBench and TPCAP against the real_lot validation scenes (seed 1000000, N
#       per family), today's planners on them by family and start distance, three pictures
#   ppo_check OUT_DIR                            docs/ppo_check.md: curves and table of the runs
#       of experiments/ppo_check/train.sh (docs/img/ppo_check_<env>.svg)
#   rl_search [BENCH_OUT]                        docs/rl_search.md, "Results": bench_rl_search's
#       Set benchmarks (build-bench/, made when BENCH_OUT, default out/rl_search/sets.json, does
#       not exist), then scripts/tables.py rl_search
#
# Common to all: run from anywhere (paths are relative to the repository root); build/ is
# configured once (Release, ccache when present) and only the tools a table needs are built. The
# ParkBench scenes are SCENARIO_DIR, else $PARKBENCH_DATA, else ../shared/parkbench/rear_in; TPCAP
# is $PARKBENCH_TPCAP_DATA, else ../shared/tpcap (scripts/download_data.sh fetches both). POLICY
# defaults to the ParkBench-trained models/ppo_cl_chunk_demo/policy.pbck. RL cases run on one
# thread (a case's time is the whole rollout on one core). Tables of one experiment's runs live
# with it: experiments/paper_recipe/ablations_table.py (docs/ppo_check.md), experiments/generalist/
# ablations.sh report (docs/generalist.md), experiments/mpi_scaling/run.sh (docs/cluster.md).
set -euo pipefail
cd "$(dirname "$0")/.."

parkbench_data=${PARKBENCH_DATA:-../shared/parkbench/rear_in}
tpcap_data=${PARKBENCH_TPCAP_DATA:-../shared/tpcap}
parkbench_policy=models/ppo_cl_chunk_demo/policy.pbck
eval_bin=build/bin/parkbench_eval

# build [DIR -DOPTION...] TARGET...: configures the build folder (default build/) once per run of
# this script, keeping the other options of its cache, and builds the targets; the build's log
# goes to stderr, so that a table on stdout stays clean.
configured=()
build() {
  local dir=build options=()
  if [[ ${1:-} == build* ]]; then
    dir=$1
    shift
    while [[ ${1:-} == -D* ]]; do options+=("$1") && shift; done
  fi
  if [[ " ${configured[*]} " != *" $dir "* ]]; then
    local launcher=()
    command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
    cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release "${options[@]}" "${launcher[@]}" >/dev/null
    configured+=("$dir")
  fi
  cmake --build "$dir" -j "$(nproc)" --target "$@" >&2
}

table_paper() {
  local scenarios=${1:-$parkbench_data} out=${2:-out/table} name label policy
  build parkbench_eval parkbench_table
  mkdir -p "$out"
  eval_rl() { # label, policy, json, [extra parkbench_eval flags]
    "$eval_bin" --planner rl --policy "$2" --scenarios "$scenarios" --label "$1" \
      --json "$out/$3.json" --csv "$out/$3.csv" "${@:4}"
  }
  eval_rl "PPO + demo CL + chunking + BC term (ours, shipped)" "$parkbench_policy" \
    ppo_cl_chunk_demo
  eval_rl "the same + safety shield (ours, shipped, --preset shielded)" \
    "$parkbench_policy" ppo_cl_chunk_demo_shielded --preset shielded
  eval_rl "the same + shield + goal shot (ours, shipped, --preset shielded_shot)" \
    "$parkbench_policy" ppo_cl_chunk_demo_shot --preset shielded_shot
  eval_rl "the same + shield + goal shot + retries (ours, shipped, --preset retry)" \
    "$parkbench_policy" ppo_cl_chunk_demo_retry --preset retry
  eval_rl "behaviour cloning only (its start)" experiments/ppo_cl_chunk_demo/bc_policy.pbck \
    bc_only --cl "✗"
  eval_rl "PPO + rollout CL + chunking (ours)" experiments/ppo_cl_chunk/policy.pbck ppo_cl_chunk
  # Policy-guided search (rl_search) with the shipped default policy, then Hybrid A* where its
  # tree holds no path; one thread, as the RL rows.
  "$eval_bin" --planner rl_search --policy models/generalist/policy.pbck \
    --scenarios "$scenarios" --threads 1 --label "rl_search: policy-guided search + Hybrid A* (ours)" \
    --json "$out/rl_search.json" --csv "$out/rl_search.csv"
  for name in ppo_cl_repeat ppo_cl ppo; do
    policy=experiments/ablations/$name/policy.pbck
    [ -f "$policy" ] || { echo "skipping $name: $policy not found"; continue; }
    case $name in
    ppo_cl_repeat) label="PPO + rollout CL + repeat chunks (ours)" ;;
    ppo_cl) label="PPO + rollout CL (ours)" ;;
    ppo) label="PPO (ours)" ;;
    esac
    eval_rl "$label" "$policy" "$name"
  done
  "$eval_bin" --planner hybrid_astar --preset paper --scenarios "$scenarios" --threads "$(nproc)" \
    --label "Hybrid A* (ours)" --json "$out/hybrid_astar.json" --csv "$out/hybrid_astar.csv"
  "$eval_bin" --planner hybrid_astar --preset paper_new --scenarios "$scenarios" \
    --threads "$(nproc)" --label "Hybrid A* (ours, paper_new)" \
    --json "$out/hybrid_astar_paper_new.json"
  "$eval_bin" --planner primitive_astar --scenarios "$scenarios" --threads "$(nproc)" \
    --set heuristic_weight=2.0,xy_resolution_m=0.15,yaw_resolution_deg=3.0 \
    --label "primitive A* (the expert, weight 2)" --json "$out/primitive_astar.json" \
    --csv "$out/primitive_astar.csv"
  local reports=("$out/hybrid_astar.json" "$out/hybrid_astar_paper_new.json"
    "$out/primitive_astar.json")
  for name in ppo ppo_cl ppo_cl_repeat ppo_cl_chunk bc_only ppo_cl_chunk_demo \
    ppo_cl_chunk_demo_shielded ppo_cl_chunk_demo_shot ppo_cl_chunk_demo_retry rl_search; do
    [ -f "$out/$name.json" ] && reports+=("$out/$name.json")
  done
  build/bin/parkbench_table "${reports[@]}" --paper | tee "$out/table.md"
}

table_planners() {
  local mode=${1:-run} out=${2:-out/planner_table}
  mkdir -p "$out"
  if [ "$mode" = table ]; then
    python3 scripts/tables.py planners "$out"
    return
  fi
  [ "$mode" = run ] || { echo "usage: scripts/results.sh planners [run|table] [OUT_DIR]" >&2; exit 2; }
  build parkbench_eval parkbench_generate
  local pin=() abs_out family budget row planner seed preset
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
  write_suite() { # NAME FILE SET...
    local name=$1 file=$2 first=1 s
    shift 2
    {
      printf '{"suite": "%s", "description": "scripts/results.sh planners", "sets": [\n' "$name"
      for s in "$@"; do
        [ $first = 1 ] || printf ',\n'
        first=0
        case $s in
        parkbench) set_entry parkbench "$(cd "$parkbench_data" && pwd)" ;;
        tpcap) set_entry tpcap "$(cd "$tpcap_data" && pwd)" ;;
        bundled) set_entry bundled "$(pwd)/scenarios" ;;
        *) set_entry "$s" "$abs_out/sets/$s" ;;
        esac
      done
      printf '\n]}\n'
    } >"$file"
  }
  local generated=(gen_rear_in gen_head_in gen_parallel gen_angled)
  write_suite generalisation_cached "$out/suite.json" parkbench "${generated[@]}" tpcap bundled
  write_suite generalisation_small "$out/suite_small.json" parkbench tpcap bundled
  write_suite generalisation_generated "$out/suite_generated.json" "${generated[@]}"
  run() { # FILE_STEM SUITE|tpcapcar BUDGET EVAL_ARGS...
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
    [ "$where" = tpcapcar ] && input=(--scenarios "$tpcap_data" --vehicle tpcap)
    echo "$(date +%T) $stem.b$budget" >&2
    "${pin[@]}" "$eval_bin" "${input[@]}" --threads 1 --time-budget "$budget" "$@" \
      --json "$json.tmp" >"$out/$stem.b$budget.log" 2>&1 &&
      mv "$json.tmp" "$json" || echo "failed: $stem.b$budget (see $out/$stem.b$budget.log)" >&2
  }
  local policy=$parkbench_policy
  for budget in 1 10; do
    run hybrid_default suite.json $budget --planner hybrid_astar
    run hybrid_paper suite.json $budget --planner hybrid_astar --preset paper
    run hybrid_paper_new suite.json $budget --planner hybrid_astar --preset paper_new
    run primitive_astar suite.json $budget --planner primitive_astar
    run gen_rl_greedy suite.json $budget --planner rl
    run gen_rl_shielded_shot suite.json $budget --planner rl --preset shielded_shot
    run gen_rl_retry suite.json $budget --planner rl --preset retry
    run rl_greedy suite.json $budget --planner rl --policy "$policy"
    run rl_shielded_shot suite.json $budget --planner rl --policy "$policy" --preset shielded_shot
    run rl_retry suite.json $budget --planner rl --policy "$policy" --preset retry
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
        else # the anytime planners use the whole budget: the two halves run as separate files
          run small_${planner}_s$seed suite_small.json 10 --planner $planner --seed $seed
          run genset_${planner}_s$seed suite_generated.json 10 --planner $planner --seed $seed
        fi
      done
    done
  done
  python3 scripts/tables.py planners "$out"
}

table_suite() {
  local out=${1:-out/suite} threads=${2:-$(nproc)}
  build parkbench_eval
  mkdir -p "$out"
  suite() { # name, then parkbench_eval flags
    local name=$1
    shift
    "$eval_bin" --suite generalisation --threads "$threads" --time-budget 10 \
      --json "$out/$name.json" "$@" | tee "$out/$name.md"
  }
  suite hybrid_astar --planner hybrid_astar --label "Hybrid A*"
  suite primitive_astar --planner primitive_astar \
    --set heuristic_weight=2.0,xy_resolution_m=0.15,yaw_resolution_deg=3.0 \
    --label "primitive A* (the expert, weight 2)"
  suite rl_greedy --planner rl --label "generalist (default policy, greedy)"
  suite rl_retry --planner rl --preset retry --label "generalist (default policy, --preset retry)"
  local parkbench_trained=(--planner rl --policy "$parkbench_policy")
  suite rl_parkbench_greedy "${parkbench_trained[@]}" --label "ParkBench-trained policy (greedy)"
  suite rl_parkbench_retry "${parkbench_trained[@]}" --preset retry \
    --label "ParkBench-trained policy (--preset retry)"
}

# robustness and test_time_aids: one parkbench_eval --sweep of the policy on the logged starts.
sweep() { # SWEEP_FILE JSON_NAME DEFAULT_OUT [POLICY] [SCENARIO_DIR] [OUT_DIR]
  local sweep_file=$1 json=$2 policy=${4:-$parkbench_policy} scenarios=${5:-$parkbench_data}
  local out=${6:-$3}
  build parkbench_eval
  mkdir -p "$out"
  "$eval_bin" --planner rl --policy "$policy" --scenarios "$scenarios" --threads 1 \
    --sweep "$sweep_file" --json "$out/$json"
}
table_robustness() { sweep configs/sweeps/robustness.json robustness.json out/robustness "$@"; }
table_test_time_aids() { sweep configs/sweeps/test_time_aids.json sweep.json out/sweep "$@"; }

table_spawn_stages() {
  local policy=${1:-$parkbench_policy} scenarios=${2:-$parkbench_data}
  local out=${3:-out/spawn_stages} presets=(greedy shielded shielded_shot retry) stage preset
  build parkbench_eval
  mkdir -p "$out"
  local header="| start |" row json
  for preset in "${presets[@]}"; do header="$header $preset |"; done
  echo "$header"
  echo "|---|$(printf -- '---:|%.0s' "${presets[@]}")"
  for stage in 1 3 5 7; do
    row="| stage $stage |"
    for preset in "${presets[@]}"; do
      json="$out/${preset}_stage$stage.json"
      "$eval_bin" --planner rl --preset "$preset" --policy "$policy" --scenarios "$scenarios" \
        --threads 1 --spawn-stage "$stage" --spawns 200 --json "$json" >/dev/null
      row="$row $(python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(f'{100*s[\"success_rate\"]:.1f} % |')" "$json")"
    done
    echo "$row"
  done
}

table_gallery() {
  local policy=${1:-$parkbench_policy} scenarios=${2:-$parkbench_data} out=docs/gallery
  build parkbench_eval parkbench_attention
  # Its own files only: docs/gallery/generated/ is the generated_gallery's.
  rm -rf "$out/rl" "$out/rl_retry" "$out/hybrid_astar" "$out"/attention_*.svg "$out/README.md"
  mkdir -p "$out/rl" "$out/rl_retry" "$out/hybrid_astar"
  "$eval_bin" --planner rl --policy "$policy" --scenarios "$scenarios" \
    --label "PPO + CL + chunking" --svg-dir "$out/rl" --json "$out/rl/eval.json"
  "$eval_bin" --planner rl --preset retry --policy "$policy" --scenarios "$scenarios" \
    --label "PPO + CL + chunking + shield + goal shot + retries" --svg-dir "$out/rl_retry" \
    --json "$out/rl_retry/eval.json"
  "$eval_bin" --planner hybrid_astar --scenarios "$scenarios" --threads "$(nproc)" \
    --label "Hybrid A*" --svg-dir "$out/hybrid_astar" --json "$out/hybrid_astar/eval.json"
  # Attention at the first and at the last decision, for the first two scenarios in name order.
  local attention=() file name decision tag planner f row
  for file in $(find "$scenarios" -maxdepth 1 -name '*.json' | sort | head -2); do
    name=$(basename "$file" .json)
    for decision in 0 -1; do
      tag=$([ "$decision" = 0 ] && echo start || echo last)
      build/bin/parkbench_attention --policy "$policy" "$file" --decision "$decision" \
        -o "$out/attention_${name}_${tag}.svg"
      attention+=("attention_${name}_${tag}.svg")
    done
  done
  {
    echo "# Gallery: the shipped policy and Hybrid A* on all ParkBench scenarios"
    echo
    echo "Made by \`scripts/results.sh gallery $policy $scenarios\`. Magenta: logged start; cyan:"
    echo "target; red: obstacles; blue: the planned path (dashed: reverse), grey footprints every 2 m."
    echo "Failed cases say so in their title. The obstacle geometry is ParkBench's (CC-BY-NC-4.0,"
    echo "by its authors; source and pinned commit in \`scripts/download_data.sh\`)."
    echo
    echo "## Attention maps"
    echo
    echo "Cross-attention weights (mean over the 2 heads) over the observed points (one per non-empty sector, up to 64), the 20"
    echo "heaviest ringed; the magenta car is the ego at that decision."
    echo
    for f in "${attention[@]}"; do echo "![$f]($f)"; done
    echo
    for planner in rl rl_retry hybrid_astar; do
      echo "## Paths: $planner"
      echo
      echo "| | | |"
      echo "|---|---|---|"
      row=()
      for f in "$out/$planner"/*.svg; do
        row+=("![$(basename "$f" .svg)]($planner/$(basename "$f"))")
        if [ ${#row[@]} -eq 3 ]; then
          echo "| ${row[0]} | ${row[1]} | ${row[2]} |"
          row=()
        fi
      done
      case ${#row[@]} in
      1) echo "| ${row[0]} | | |" ;;
      2) echo "| ${row[0]} | ${row[1]} | |" ;;
      esac
      echo
    done
  } >"$out/README.md"
  echo "wrote $out/README.md"
}

table_generated_gallery() {
  local out=docs/gallery/generated seed=1000000 work family level row f
  work=$(mktemp -d)
  # shellcheck disable=SC2064 # the folder is known now; a trap runs after the function returned
  trap "rm -rf '$work'" EXIT
  build parkbench_generate parkbench_eval
  rm -rf "$out" && mkdir -p "$out"
  for family in rear_in head_in parallel angled; do
    for level in easy medium hard; do
      build/bin/parkbench_generate --family "$family" --level "$level" --n 1 --seed "$seed" \
        --out "$work/scenes" >/dev/null
    done
  done
  "$eval_bin" --planner hybrid_astar --scenarios "$work/scenes" --threads "$(nproc)" \
    --label "Hybrid A*" --svg-dir "$out" --json "$work/eval.json" | tee "$work/table.txt"
  {
    echo "# Gallery: generated scenes with Hybrid A*'s paths"
    echo
    echo "Made by \`scripts/results.sh generated_gallery\`: for each family the first kept scene of the"
    echo "easy, medium and hard level of validation seed $seed (\`parkbench_generate --family F --level L"
    echo "--n 1 --seed $seed\`), planned by \`parkbench_eval --planner hybrid_astar\` (default config,"
    echo "10 s budget). Magenta: start; cyan: target; red: obstacles; blue: the path (dashed: reverse),"
    echo "grey footprints every 2 m. The generator is described in [docs/generator.md](../../generator.md)."
    echo
    grep '^|' "$work/table.txt" || true
    echo
    for family in rear_in head_in parallel angled; do
      echo "## $family"
      echo
      echo "| easy | medium | hard |"
      echo "|---|---|---|"
      row="|"
      for level in easy medium hard; do
        f=$(cd "$out" && find . -maxdepth 1 -name "${family}_${level}_${seed}_*.svg" | sort |
          head -1)
        row="$row ![${family} ${level}](${f#./}) |"
      done
      echo "$row"
      echo
    done
  } >"$out/README.md"
}

table_generator() {
  local threads=${1:-$(nproc)} n=${2:-50} out=docs/generator gen=build/bin/parkbench_generate
  local work level suffix family line c d r g k per
  work=$(mktemp -d)
  # shellcheck disable=SC2064 # the folder is known now; a trap runs after the function returned
  trap "rm -rf '$work'" EXIT
  build parkbench_generate
  mkdir -p "$out"
  for level in medium dead_end; do
    suffix=$([ "$level" = medium ] && echo "" || echo "_$level")
    "$gen" --family rear_in --level "$level" --n 200 --seed 0 --threads "$threads" \
      --out "$work/generated_rear_in$suffix"
    if [ -d "$parkbench_data" ]; then
      "$gen" --measure "$parkbench_data" --measure-against "$work/generated_rear_in$suffix" \
        --table "$out/measure$suffix.md" --plot "$out/measure$suffix.svg" 2>/dev/null
    else
      echo "no ParkBench copy at $parkbench_data: measuring the generated set only" >&2
      "$gen" --measure "$work/generated_rear_in$suffix" --table "$out/measure$suffix.md" \
        --plot "$out/measure$suffix.svg"
    fi
  done
  {
    echo "| family | level | kept | candidates | discarded | discard rate | generate [s] | check [s] | check per candidate [s] |"
    echo "|---|---|---|---|---|---|---|---|---|"
    for family in rear_in head_in parallel angled; do
      for level in easy medium hard dead_end; do
        line=$("$gen" --family "$family" --level "$level" --n "$n" --seed 0 --threads "$threads" \
          --out "$work/$family.$level" | tail -1)
        # "candidates C, discarded D (R %), generate G s, check K s"
        read -r c d r g k <<<"$(echo "$line" | sed -E 's/candidates ([0-9]+), discarded ([0-9]+) \(([0-9.]+) %\), generate ([0-9.]+) s, check ([0-9.]+) s/\1 \2 \3 \4 \5/')"
        per=$(awk -v k="$k" -v c="$c" -v t="$threads" 'BEGIN { printf "%.3f", k * t / c }')
        echo "| $family | $level | $n | $c | $d | $r % | $g | $k | $per |"
      done
    done
  } | tee "$out/discard_rates.md"
  echo "threads: $threads (check per candidate = check wall time x threads / candidates)" >&2
}

table_ppo_check() {
  local out=${1:?usage: scripts/results.sh ppo_check OUT_DIR (the runs of experiments/ppo_check/train.sh)}
  local -A zoo=([cartpole]=500 [acrobot]=-73.5)
  local -A target=([cartpole]=475 [acrobot]=-100)
  local -A title=([cartpole]="CartPole-v1" [acrobot]="Acrobot-v1")
  local env seed csvs hits s wall user sys mean ok
  build parkbench_curve
  # One number of a summary.json (nlohmann's 2-space layout: one key per line).
  field() { sed -n "s/^ *\"$2\": \([^,]*\),\{0,1\}$/\1/p" "$1"; }
  for env in cartpole acrobot; do
    csvs=()
    for seed in 0 1 2 3 4; do csvs+=("$out/${env}_s${seed}/progress.csv=seed $seed"); done
    build/bin/parkbench_curve "${csvs[@]}" --column eval_mean_return \
      --title "${title[$env]}: our PPO, RL Zoo hyper-parameters (greedy evaluation, 20 episodes)" \
      --y-label "mean evaluation return" --reference "${zoo[$env]}=RL Zoo PPO (${zoo[$env]})" \
      -o "docs/img/ppo_check_${env}.svg" >/dev/null
    echo "| ${title[$env]} | seed | env steps | eval mean +- std (20 ep.) | >= ${target[$env]} | wall s | CPU s (user+sys) |"
    echo "|---|---|---|---|---|---|---|"
    hits=0
    for seed in 0 1 2 3 4; do
      s="$out/${env}_s${seed}/summary.json"
      read -r wall user sys <"$out/${env}_s${seed}.time"
      mean=$(field "$s" eval_mean_return)
      ok=$(awk -v m="$mean" -v t="${target[$env]}" 'BEGIN { print (m >= t) ? "yes" : "no" }')
      [ "$ok" = yes ] && hits=$((hits + 1))
      printf "| | %s | %s | %.1f +- %.1f | %s | %s | %.1f |\n" "$seed" "$(field "$s" steps)" \
        "$mean" "$(field "$s" eval_std_return)" "$ok" "$wall" \
        "$(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }')"
    done
    echo "| | **$hits of 5** | | | | | |"
    echo
  done
}

table_rl_search() {
  local bench_out=${1:-out/rl_search/sets.json}
  if [ ! -f "$bench_out" ]; then
    build build-bench -DPARKBENCH_BUILD_BENCHMARKS=ON bench_rl_search
    mkdir -p "$(dirname "$bench_out")"
    build-bench/bin/bench_rl_search --benchmark_filter=Set --benchmark_out="$bench_out" \
      --benchmark_out_format=json >&2
  fi
  python3 scripts/tables.py rl_search "$bench_out"
}

# real_lot [THREADS] [N]: the numbers and pictures of docs/generator.md, "Real car parks".
table_real_lot() {
local threads=${1:-$(nproc)} n=${2:-25}
out=docs/generator
img=docs/img/real_lot
work=$(mktemp -d)
# shellcheck disable=SC2064 # the folder is known now
trap "rm -rf '$work'" EXIT
build parkbench_generate parkbench_eval
mkdir -p "$out" "$img" "$work/all"
gen=build/bin/parkbench_generate
eval=build/bin/parkbench_eval

for family in rear_in head_in parallel angled; do
  "$gen" --family "$family" --level real_lot --n "$n" --seed 1000000 --threads "$threads" \
    --out "$work/$family" --quiet
  cp "$work/$family"/*.json "$work/all/"
done
cp -r "$work/all" "$work/real_lot_val"

for against in parkbench tpcap; do
  dir=$([ "$against" = parkbench ] && echo "$parkbench_data" || echo "$tpcap_data")
  suffix=$([ "$against" = parkbench ] && echo "" || echo "_tpcap")
  if [ -d "$dir" ]; then
    "$gen" --measure "$dir" --measure-against "$work/real_lot_val" \
      --table "$out/measure_real_lot$suffix.md" 2>/dev/null >/dev/null
  else
    echo "no $against copy at $dir: skipping its measures" >&2
  fi
done

declare -A label=([hybrid_default]="hybrid_astar" [hybrid_paper]="hybrid_astar --preset paper"
  [rl]="rl (experiments/generalist/policy.pbck, unmasked)")
for method in hybrid_default hybrid_paper rl; do
  case $method in
    hybrid_default) flags=(--planner hybrid_astar) ;;
    hybrid_paper) flags=(--planner hybrid_astar --preset paper) ;;
    # The generalist recipe's policy without the action mask: what the scenes' starts beat.
    rl) flags=(--planner rl --policy experiments/generalist/policy.pbck --preset unmasked) ;;
  esac
  "$eval" "${flags[@]}" --scenarios "$work/real_lot_val" --threads "$threads" --time-budget 10 \
    --csv "$work/$method.csv" --quiet >/dev/null 2>&1 || true
done

python3 - "$work" "$out/real_lot_planners.md" <<'EOF'
import csv, glob, json, math, os, sys
work, table = sys.argv[1], sys.argv[2]
distance = {}
for f in glob.glob(os.path.join(work, "real_lot_val", "*.json")):
    request = json.load(open(f))["Frames"]["0"]["PlanningRequest"]
    s = request["m_startPosture"]["m_pose"]
    t = request["m_targetArea"]["m_targetPosture"]["m_pose"]
    distance[os.path.basename(f)[:-5]] = math.hypot(s[0] - t[0], s[1] - t[1])
methods = [("hybrid_default", "hybrid_astar (default)"), ("hybrid_paper", "hybrid_astar (paper)"),
           ("rl", "rl (shipped policy)")]
families = ["rear_in", "head_in", "parallel", "angled"]
bins = [(5, 10), (10, 20), (20, 30), (30, 40.001)]
rows = {m: list(csv.DictReader(open(os.path.join(work, m + ".csv")))) for m, _ in methods}

def cell(rs):
    ok = [r for r in rs if r["success"] == "1"]
    times = sorted(float(r["time_s"]) for r in ok)
    median = times[len(times) // 2] if times else float("nan")
    return f"{100.0 * len(ok) / max(1, len(rs)):.0f} % ({len(ok)}/{len(rs)}), {median:.3f} s"

lines = ["| planner | " + " | ".join(families) + " | all |", "|---" * (len(families) + 2) + "|"]
for m, name in methods:
    per = [cell([r for r in rows[m] if r["scenario"].startswith(f + "_real_lot")]) for f in families]
    lines.append(f"| {name} | " + " | ".join(per) + f" | {cell(rows[m])} |")
lines += ["", "| planner | " + " | ".join(f"start {lo}-{round(hi)} m" for lo, hi in bins) + " |",
          "|---" * (len(bins) + 1) + "|"]
for m, name in methods:
    per = []
    for lo, hi in bins:
        rs = [r for r in rows[m] if lo <= distance[r["scenario"]] < hi]
        ok = sum(r["success"] == "1" for r in rs)
        per.append(f"{ok}/{len(rs)}")
    lines.append(f"| {name} | " + " | ".join(per) + " |")
open(table, "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
EOF

# Pictures: a start in the same aisle, one round the corner, one from the second aisle.
for scene in rear_in_real_lot_1000000_0 head_in_real_lot_1000000_1 rear_in_real_lot_1000000_4; do
  "$eval" --planner hybrid_astar --scenarios "$work/real_lot_val" --only "$scene" \
    --svg-dir "$work/svg" --quiet >/dev/null 2>&1 || true
  sed '/<circle/d' "$work/svg/$scene.svg" >"$img/$scene.svg"
done
ls -l "$img"
}

usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; }
table=${1:-}
case $table in
-h | --help) usage ;;
"" | -*)
  usage >&2
  exit 2
  ;;
*)
  if ! declare -F "table_$table" >/dev/null; then
    echo "results.sh: no table '$table' (scripts/results.sh --help lists them)" >&2
    exit 2
  fi
  shift
  "table_$table" "$@"
  ;;
esac
