#!/usr/bin/env bash
# The real_lot numbers and pictures of docs/generator.md ("Real car parks"), on the validation
# sets only (seed 1000000, the generalisation suite's lot_*_val sets; never the test sets):
#  1. scene measures: ParkBench and TPCAP (where present) against the real_lot validation scenes
#     of all four families: docs/generator/measure_real_lot.md, measure_real_lot_tpcap.md;
#  2. today's planners on those scenes (Hybrid A* default and paper presets, the shipped RL
#     policy; 10 s budget), by family and by start distance: docs/generator/real_lot_planners.md;
#  3. pictures of three validation scenes with Hybrid A*'s path: docs/img/real_lot/*.svg (the
#     obstacle points are left out of the files, which keep the outlines, to keep them small).
#   scripts/real_lot_report.sh [THREADS] [N]
set -euo pipefail
cd "$(dirname "$0")/.."
threads=${1:-$(nproc)}
n=${2:-25}
parkbench=${PARKBENCH_DATA:-../shared/parkbench/rear_in}
tpcap=${PARKBENCH_TPCAP_DATA:-../shared/tpcap}
out=docs/generator
img=docs/img/real_lot
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_generate parkbench_eval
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
  dir=$([ "$against" = parkbench ] && echo "$parkbench" || echo "$tpcap")
  suffix=$([ "$against" = parkbench ] && echo "" || echo "_tpcap")
  if [ -d "$dir" ]; then
    "$gen" --measure "$dir" --measure-against "$work/real_lot_val" \
      --table "$out/measure_real_lot$suffix.md" 2>/dev/null >/dev/null
  else
    echo "no $against copy at $dir: skipping its measures" >&2
  fi
done

declare -A label=([hybrid_default]="hybrid_astar" [hybrid_paper]="hybrid_astar --preset paper"
  [rl]="rl (models/generalist/policy.pbck)")
for method in hybrid_default hybrid_paper rl; do
  case $method in
    hybrid_default) flags=(--planner hybrid_astar) ;;
    hybrid_paper) flags=(--planner hybrid_astar --preset paper) ;;
    rl) flags=(--planner rl) ;;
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
