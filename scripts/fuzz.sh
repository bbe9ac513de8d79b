#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (clang 14, ASan + UBSan) in build-fuzz/ and runs each
# for SECONDS (default 30): first once over its regression inputs fuzz/regressions/NAME/ (every
# crash found so far), then fuzzing from the seeds (made from scenarios/ and models/ at configure
# time) with the JSON-key dictionary, as many targets at a time as there are cores. Any crash
# fails the script; its input is left in build-fuzz/fuzz/. Runs at nice 19 (the machine may be
# shared). PARKBENCH_FUZZERS picks a subset.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
build=${PARKBENCH_FUZZ_BUILD_DIR:-build-fuzz}
names=${PARKBENCH_FUZZERS:-scenario tpcap config checkpoint path planners sweep}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
  -DPARKBENCH_FUZZ=ON -DPARKBENCH_BUILD_TESTS=OFF \
  -DPARKBENCH_BUILD_EXAMPLES=OFF -DPARKBENCH_BUILD_TOOLS=OFF -DPARKBENCH_WERROR=OFF \
  ${PARKBENCH_CMAKE_ARGS:-} >/dev/null
targets=()
for name in $names; do targets+=("fuzz_$name"); done
nice -n 19 cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"
# Regression inputs first, one target after the other (they take a second), then the timed
# fuzzing, as many targets at a time as there are cores (each fuzzer is one process).
for name in $names; do
  if compgen -G "fuzz/regressions/$name/*" >/dev/null; then
    echo "--- fuzz_$name: regression inputs"
    "$build/bin/fuzz_$name" fuzz/regressions/"$name"/*
  fi
done
fuzz_one() {
  local name=$1 corpus="$build/fuzz/corpus/$1" dict=()
  mkdir -p "$corpus"
  case $name in scenario|config|path|sweep) dict=(-dict=fuzz/json.dict) ;; esac
  local rc=0
  nice -n 19 "$build/bin/fuzz_$name" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 \
    -print_final_stats=1 "${dict[@]}" -artifact_prefix="$build/fuzz/crash_${name}_" \
    "$corpus" "$build/fuzz/seeds/$name" >"$build/fuzz/$name.log" 2>&1 || rc=$?
  echo "$rc" >"$build/fuzz/$name.rc"
}
echo "--- fuzzing each target for ${seconds} s, $(nproc) at a time"
running=0
for name in $names; do
  rm -f "$build/fuzz/$name.rc"
  fuzz_one "$name" &
  running=$((running + 1))
  if [ "$running" -ge "$(nproc)" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait
failed=0
for name in $names; do
  log="$build/fuzz/$name.log"
  rc=$(cat "$build/fuzz/$name.rc" 2>/dev/null || echo "missing")
  echo "--- fuzz_$name"
  grep -E "^#[0-9]+[[:space:]]+(INITED|DONE)|stat::number_of_executed_units" "$log" || true
  if [ "$rc" != 0 ]; then
    tail -n 60 "$log"
    echo "fuzz_$name: crashed (exit $rc; input and log in $build/fuzz/)"
    failed=1
  fi
done
[ "$failed" -eq 0 ] || exit 1
echo "fuzzers: no crash"
