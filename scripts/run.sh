#!/usr/bin/env bash
# The main job of the README: installs dependencies, builds, then evaluates Hybrid A* and the
# shipped policy (models/ppo_cl_chunk_demo/policy.pbck; greedy, and with the test-time aids) from
# the logged start poses and prints the paper's table. Scenarios: the first argument, else $PARKBENCH_DATA, else
# ../shared/parkbench/rear_in when present, else the bundled scenarios/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPARKBENCH_BUILD_TESTS=OFF >/dev/null
# scripts/check_test_command.sh stops here, to check the README's order: this, then test.sh.
[ -n "${PARKBENCH_CONFIGURE_ONLY:-}" ] && exit 0
cmake --build build -j "$(nproc)" --target parkbench_eval parkbench_table parkbench_render parkbench_train
default=scenarios
[ -d ../shared/parkbench/rear_in ] && default=../shared/parkbench/rear_in
scenarios=${1:-${PARKBENCH_DATA:-$default}}
mkdir -p out
build/bin/parkbench_eval --planner hybrid_astar --scenarios "$scenarios" --threads "$(nproc)" \
  --label "Hybrid A*" --json out/hybrid_astar.json --svg-dir out/hybrid_astar_svg
reports=(out/hybrid_astar.json)
if [ -f models/ppo_cl_chunk_demo/policy.pbck ]; then
  # One thread: each case's time is the whole policy rollout on one core.
  build/bin/parkbench_eval --planner rl --policy models/ppo_cl_chunk_demo/policy.pbck \
    --scenarios "$scenarios" --label "PPO + CL + chunking (ours)" --json out/rl.json --svg-dir out/rl_svg
  build/bin/parkbench_eval --planner rl --preset shielded --policy models/ppo_cl_chunk_demo/policy.pbck \
    --scenarios "$scenarios" --label "PPO + CL + chunking + shield (ours)" --json out/rl_shielded.json \
    --svg-dir out/rl_shielded_svg
  build/bin/parkbench_eval --planner rl --preset retry --policy models/ppo_cl_chunk_demo/policy.pbck \
    --scenarios "$scenarios" --label "PPO + CL + chunking + shield + goal shot + retries (ours)" \
    --json out/rl_retry.json --svg-dir out/rl_retry_svg
  reports+=(out/rl.json out/rl_shielded.json out/rl_retry.json)
fi
echo
echo "Scenarios: $scenarios"
build/bin/parkbench_table "${reports[@]}" --paper
echo "per-case results and SVG paths in out/"
