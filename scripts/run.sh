#!/usr/bin/env bash
# The main job of the README on bundled defaults: installs dependencies, builds, then evaluates
# the planners on the bundled scenarios and prints the paper's table. Pass a scenario folder
# (e.g. ../shared/parkbench/rear_in) as the first argument to evaluate another set.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPARKBENCH_BUILD_TESTS=OFF >/dev/null
cmake --build build -j "$(nproc)" --target parkbench_eval parkbench_render parkbench_train
scenarios=${1:-scenarios}
mkdir -p out
build/bin/parkbench_eval --planner hybrid_astar --scenarios "$scenarios" --threads "$(nproc)" \
  --json out/hybrid_astar.json --svg-dir out/hybrid_astar_svg
if [ -f models/ppo_cl_chunk/policy.pbck ]; then
  build/bin/parkbench_eval --planner rl --policy models/ppo_cl_chunk/policy.pbck \
    --scenarios "$scenarios" --json out/rl.json --svg-dir out/rl_svg
fi
echo "results and SVG paths in out/"
