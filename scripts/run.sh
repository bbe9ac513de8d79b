#!/usr/bin/env bash
# The main job of the README: installs dependencies, builds, then evaluates Hybrid A*, the
# policy-guided search rl_search, and the two shipped policies (the default
# models/generalist/policy.pbck and the ParkBench-trained models/ppo_cl_chunk_demo/policy.pbck;
# greedy, and with the test-time aids) from the logged start poses and prints the paper's table. Scenarios: the first argument, else $PARKBENCH_DATA, else
# ../shared/parkbench/rear_in when present, else the bundled scenarios/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
# ccache as in scripts/test.sh: it only shortens rebuilds, results are the same without it.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPARKBENCH_BUILD_TESTS=OFF "${launcher[@]}" >/dev/null
# .ci/check_test_command.sh stops here, to check the README's order: this, then test.sh.
[ -n "${PARKBENCH_CONFIGURE_ONLY:-}" ] && exit 0
cmake --build build -j "$(nproc)" --target parkbench_eval parkbench_table parkbench_render parkbench_train
default=scenarios
[ -d ../shared/parkbench/rear_in ] && default=../shared/parkbench/rear_in
scenarios=${1:-${PARKBENCH_DATA:-$default}}
mkdir -p out
build/bin/parkbench_eval --planner hybrid_astar --scenarios "$scenarios" --threads "$(nproc)" \
  --label "Hybrid A*" --json out/hybrid_astar.json --svg-dir out/hybrid_astar_svg
# Policy-guided search with the shipped default policy, then Hybrid A* where its tree holds no
# path (docs/rl_search.md); one thread, as the policy rows.
build/bin/parkbench_eval --planner rl_search --scenarios "$scenarios" --threads 1 \
  --label "rl_search: policy-guided search + Hybrid A*" --json out/rl_search.json \
  --svg-dir out/rl_search_svg
reports=(out/hybrid_astar.json out/rl_search.json)
# The shipped default policy (models/generalist/: generated scenes only, never ParkBench), then the
# ParkBench-trained policy of the paper's table (on ParkBench its numbers are training numbers).
# One thread: each case's time is the whole policy rollout on one core.
rl_rows() {  # policy label-prefix file-prefix
  build/bin/parkbench_eval --planner rl --policy "$1" --scenarios "$scenarios" --threads 1 \
    --label "$2" --json "out/$3.json" --svg-dir "out/$3_svg"
  build/bin/parkbench_eval --planner rl --preset retry --policy "$1" --scenarios "$scenarios" \
    --threads 1 --label "$2 + shield + goal shot + retries" --json "out/$3_retry.json" \
    --svg-dir "out/$3_retry_svg"
  reports+=("out/$3.json" "out/$3_retry.json")
}
rl_rows models/generalist/policy.pbck "PPO generalist (ours, never saw ParkBench)" rl
rl_rows models/ppo_cl_chunk_demo/policy.pbck "PPO + CL + chunking (ours, trained on ParkBench)" \
  rl_parkbench
echo
echo "Scenarios: $scenarios"
build/bin/parkbench_table "${reports[@]}" --paper
echo "per-case results and SVG paths in out/"
