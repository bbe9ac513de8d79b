#!/usr/bin/env bash
# The generalist v2 against its one-change runs, compared at equal PPO
# updates on the 160 validation scenes (docs/generalist.md), and v2 against its run
# without chunking at equal env steps (an update of it holds a quarter of v2's steps).
#   experiments/generalist/ablations.sh report   # the validation tables,
#       docs/img/generalist_ablations.svg and docs/img/generalist_no_chunking.svg
#   experiments/generalist/ablations.sh eval     # each run's best.pbck, greedy, on the
#       generalisation suite
# A run is NAME=PROGRESS[=POLICY]; the defaults are the committed runs in experiments/. Override
# with RUNS="NAME=path/progress.csv[.gz|.xz]=path/best.pbck ..." (the runs compared at equal
# updates) and NO_CHUNKING=path/progress.csv[.gz]=path/best.pbck; BIN (default build/bin) picks the
# binaries, OUT (default out/generalist_ablations) where the suite reports go.
set -euo pipefail
cd "$(dirname "$0")/../.."
mode=${1:?usage: $0 report|eval}
bin=${BIN:-build/bin}
out=${OUT:-out/generalist_ablations}
runs=(v2=experiments/generalist/progress.csv.gz=experiments/generalist/policy.pbck
  fixed_curriculum=experiments/generalist_fixed_curriculum/progress.csv.gz=experiments/generalist_fixed_curriculum/best.pbck
  no_demos=experiments/generalist_no_demos/progress.csv.gz=experiments/generalist_no_demos/best.pbck)
[[ -n ${RUNS:-} ]] && read -r -a runs <<<"$RUNS"
no_chunking=${NO_CHUNKING:-experiments/generalist_no_chunking/progress.csv.gz=experiments/generalist_no_chunking/best.pbck}
mkdir -p "$out"
# A progress file's CSV text, whether plain, gzipped or xz-compressed.
unpack() {
  case $1 in
  *.gz) gunzip -c "$1" ;;
  *.xz) xz -dc "$1" ;;
  *) cat "$1" ;;
  esac
}

case $mode in
report)
  specs=()
  for run in "${runs[@]}"; do
    IFS='=' read -r name progress _ <<<"$run"
    specs+=("$progress=$name")
  done
  python3 experiments/generalist/compare_validation.py "${specs[@]}" --window 2500
  # The plot: every run cut at the last update that all of them reached (equal budget).
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  last=""
  for run in "${runs[@]}"; do
    IFS='=' read -r name progress _ <<<"$run"
    unpack "$progress" >"$tmp/$name.csv"
    n=$(tail -n 1 "$tmp/$name.csv" | cut -d, -f1)
    [[ -z $last || $n -lt $last ]] && last=$n
  done
  curves=()
  for run in "${runs[@]}"; do
    IFS='=' read -r name _ <<<"$run"
    awk -F, -v last="$last" 'NR == 1 || $1 <= last' "$tmp/$name.csv" >"$tmp/$name.cut.csv"
    curves+=("$tmp/$name.cut.csv=$name")
  done
  "$bin/parkbench_curve" "${curves[@]}" --column val_success --y-min 0 --y-max 1 \
    --title "greedy success on the 160 validation scenes, updates 1-$last" \
    --y-label "validation success" -o docs/img/generalist_ablations.svg
  # Without chunking, against the first run (v2) at equal env steps.
  IFS='=' read -r v2_name v2_progress _ <<<"${runs[0]}"
  IFS='=' read -r nc_progress _ <<<"$no_chunking"
  echo
  python3 experiments/generalist/compare_validation.py "$v2_progress=$v2_name" "$nc_progress=no_chunking" \
    --by steps --window 5
  unpack "$nc_progress" >"$tmp/nc.csv"
  steps=$(tail -n 1 "$tmp/nc.csv" | cut -d, -f2)
  awk -F, -v last="$steps" 'NR == 1 || $2 <= last' "$tmp/$v2_name.csv" >"$tmp/v2.steps.csv"
  "$bin/parkbench_curve" "$tmp/v2.steps.csv=$v2_name, chunks of 4" "$tmp/nc.csv=no chunking" \
    --column val_success --y-min 0 --y-max 1 \
    --title "greedy success on the 160 validation scenes, equal env steps" \
    --y-label "validation success" -o docs/img/generalist_no_chunking.svg
  ;;
eval)
  for run in "${runs[@]}" "no_chunking=$no_chunking"; do
    IFS='=' read -r name _ policy <<<"$run"
    [[ -n $policy ]] || continue
    "$bin/parkbench_eval" --suite generalisation --planner rl --policy "$policy" --threads 1 \
      --label "$name" --json "$out/$name.json"
  done
  ;;
*)
  echo "usage: $0 report|eval" >&2
  exit 2
  ;;
esac
