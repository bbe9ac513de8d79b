#!/usr/bin/env bash
# The planner table of docs/planners.md: every classical planner on ParkBench and TPCAP, 1 s and
# 10 s budgets, one thread; the OMPL planners over seeds 1-3. Writes one JSON per run under
# OUT_DIR and prints the markdown table (success %, median / mean time, length, direction changes;
# sampling planners: mean over seeds with [min, max]).
#   scripts/planners_table.sh [run|table] [PARKBENCH_DIR] [TPCAP_DIR] [OUT_DIR]
# ONLY=REGEX restricts the runs (matched against "planner|preset|set|budget|seed").
# LONG_SEEDS (default "1 2 3"): seeds of the anytime planners (RRT*, BIT*) at 10 s.
# LONG_SETS (default "parkbench tpcap"): sets of the anytime planners at 10 s.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-run}
parkbench=${2:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
tpcap=${3:-../shared/tpcap}
out=${4:-out/planners}
long_seeds=${LONG_SEEDS:-1 2 3}
long_sets=${LONG_SETS:-parkbench tpcap}
mkdir -p "$out"
if [ "$mode" = run ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build -j "$(nproc)" --target parkbench_eval >/dev/null
fi
planners=("hybrid_astar|default" "hybrid_astar|paper" "hybrid_astar|paper_new" "primitive_astar|"
  "ompl_rrtconnect|" "ompl_rrtstar|" "ompl_bitstar|")
if [ "$mode" = run ]; then
  for entry in "${planners[@]}"; do
    planner=${entry%%|*}
    preset=${entry#*|}
    seeds=1
    case $planner in ompl_*) seeds="1 2 3" ;; esac
    for set in parkbench tpcap; do
      dir=$parkbench
      [ "$set" = tpcap ] && dir=$tpcap
      for budget in 1 10; do
        run_seeds=$seeds
        if [ "$budget" = 10 ] && { [ "$planner" = ompl_rrtstar ] || [ "$planner" = ompl_bitstar ]; }; then
          run_seeds=$long_seeds
          case " $long_sets " in *" $set "*) ;; *) continue ;; esac
        fi
        for seed in $run_seeds; do
          key="$planner|$preset|$set|$budget|$seed"
          [[ -n "${ONLY:-}" && ! "$key" =~ $ONLY ]] && continue
          json="$out/${planner}_${preset:-none}_${set}_${budget}s_seed${seed}.json"
          build/bin/parkbench_eval --planner "$planner" ${preset:+--preset "$preset"} \
            --scenarios "$dir" --threads 1 --time-budget "$budget" --seed "$seed" \
            --json "$json" >/dev/null 2>&1
          echo "done $key" >&2
        done
      done
    done
  done
fi
python3 - "$out" <<'PY'
import glob, json, os, statistics, sys
out = sys.argv[1]
runs = {}
for f in sorted(glob.glob(os.path.join(out, "*.json"))):
    stem = os.path.basename(f)[:-5]
    name, seed = stem.rsplit("_seed", 1)
    runs.setdefault(name, []).append(json.load(open(f)))
def stats(run):
    ok = [c for c in run["cases"] if c["success"]]
    t = [c["time_s"] for c in ok]
    return (100.0 * len(ok) / len(run["cases"]),
            statistics.median(t) * 1e3 if t else float("nan"),
            statistics.mean(t) * 1e3 if t else float("nan"),
            statistics.mean(c["distance_m"] for c in ok) if ok else float("nan"),
            statistics.mean(c["pivots"] for c in ok) if ok else float("nan"))
def cell(values, fmt):
    m = statistics.mean(values)
    return fmt % m if len(values) == 1 else (fmt + " [" + fmt + ", " + fmt + "]") % (m, min(values), max(values))
print("| planner | set | budget | seeds | success (%) | median time (ms) | mean time (ms) | length (m) | direction changes |")
print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
order = ["hybrid_astar_default", "hybrid_astar_paper_", "hybrid_astar_paper_new", "primitive_astar",
         "ompl_rrtconnect", "ompl_rrtstar", "ompl_bitstar"]
def rank(name):
    for i, o in enumerate(order):
        if name.startswith(o) and not (o == "hybrid_astar_paper_" and "paper_new" in name):
            return (i, name)
    return (len(order), name)
for name in sorted(runs, key=rank):
    planner, rest = name.rsplit("_", 2)[0], name.rsplit("_", 2)[1:]
    group, budget = rest
    label = planner.replace("_none", "").replace("hybrid_astar_", "hybrid_astar (") 
    if label.startswith("hybrid_astar ("): label += ")"
    s = [stats(r) for r in runs[name]]
    cols = [cell([x[k] for x in s], f) for k, f in enumerate(["%.1f", "%.1f", "%.1f", "%.1f", "%.2f"])]
    print(f"| {label} | {group} | {budget} | {len(s)} | " + " | ".join(cols) + " |")
PY
