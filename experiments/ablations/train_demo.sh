#!/usr/bin/env bash
# The chunking ablation of the shipped recipe (docs/results.md, "Ablation: chunking in the demo
# recipe"): the same config as experiments/ppo_cl_chunk_demo (demonstration curriculum, cloning
# warm start of 30 epochs, cloning term 0.3, 1,184 demonstrations) from scratch at lr 3e-4, one
# thread, with and without h = 4 chunking (configs: experiments/ablations/NAME/config.json):
#   demo_no_chunking   h = 1, 2.12 M primitive steps (2,075 updates; 24 min here)
#   demo_chunking_2m   h = 4, the same 2.12 M steps (529 updates; 1.4 min)
#   demo_chunking_8m   h = 4, 8.0 M steps (1,986 updates; 6.8 min)
#   experiments/ablations/train_demo.sh [RUN_ROOT] [SCENARIO_DIR]
# Defaults: runs/demo_ablations and $PARKBENCH_DATA, else ../shared/parkbench/rear_in. The
# demonstrations are experiment ppo_cl_chunk_demo's (its recipe's parkbench_demos command), made
# once into RUN_ROOT/demonstrations.json (~13 min on 2 cores) and set as each config's
# "demonstrations".
set -euo pipefail
cd "$(dirname "$0")/../.."
root=${1:-runs/demo_ablations}
scenarios=${2:-${PARKBENCH_DATA:-../shared/parkbench/rear_in}}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_train parkbench_demos
demos=$root/demonstrations.json
if [ ! -f "$demos" ]; then
  mkdir -p "$root"
  build/bin/parkbench_demos --scenarios "$scenarios" \
    --config experiments/ppo_cl_chunk_demo/config.json --extra 8 --seed 1 --threads "$(nproc)" --out "$demos"
fi
for entry in demo_no_chunking:2124800 demo_chunking_2m:2124800 demo_chunking_8m:8000000; do
  name=${entry%%:*}
  build/bin/parkbench_train --scenarios "$scenarios" \
    --config "experiments/ablations/$name/config.json" --set "demonstrations=\"$demos\"" \
    --out "$root/$name" --demos "$demos" --set expert/bc_epochs=30,expert/bc_learning_rate=1e-3 --threads 1 \
    --total-steps "${entry#*:}"
done
