#!/usr/bin/env bash
# Measures parkbench_train on 1 process and on N ranks (default 2) with this folder's config.json
# (the generalist recipe's PPO sizes on the bundled scenes; docs/cluster.md, "Scaling"): steps/s
# and the time per update split into rollout, rollout exchange, shard compute, shard exchange
# and the rest of the learner, as means over the updates after the first.
#   experiments/mpi_scaling/run.sh [RANKS...]      e.g. experiments/mpi_scaling/run.sh 2 4
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/bin/parkbench_train
[ -x "$bin" ] || { echo "build parkbench_train first (scripts/run.sh)"; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "ranks  steps/s  collect_s  (rollout exchange)  learn_s  (shards  shard exchange  rest)"
for ranks in 1 "${@:-2}"; do
  launch=()
  [ "$ranks" -gt 1 ] && launch=(mpirun --oversubscribe -np "$ranks")
  "${launch[@]}" "$bin" --scenarios scenarios --config experiments/mpi_scaling/config.json \
    --out "$out/r$ranks" --verbose > "$out/r$ranks.log" 2>&1
  # rank 0's debug lines: "update U: collect C s (rollout exchange G s), learn L s (shards S s,
  # shard exchange X s)"; the info line's "N steps/s".
  awk -v ranks="$ranks" '
    / update [0-9]+: collect / && !/rank [1-9]/ {
      for (i = 1; i <= NF; ++i) {
        if ($i == "collect") c = $(i + 1); if ($i == "exchange" && $(i - 1) == "(rollout") g = $(i + 1)
        if ($i == "learn") l = $(i + 1); if ($i == "(shards") s = $(i + 1)
        if ($i == "exchange" && $(i - 1) == "shard") x = $(i + 1)
      }
      if (++n > 1) { C += c; G += g; L += l; S += s; X += x; k++ }
    }
    / info update [0-9]+ .*steps\/s/ && !/rank [1-9]/ {
      for (i = 1; i <= NF; ++i) if ($i == "steps/s") { sps += $(i - 1); m++ }
    }
    END { printf "%5d  %7.0f  %9.4f  (%.4f)  %8.4f  (%.4f  %.4f  %.4f)\n", ranks, sps / m,
          C / k, G / k, L / k, S / k, X / k, (L - S - X) / k }' "$out/r$ranks.log"
  cmp -s "$out/r1/policy.pbck" "$out/r$ranks/policy.pbck" || echo "  (policy differs from 1 process!)"
done
