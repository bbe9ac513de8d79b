#!/usr/bin/env bash
# The test command of the README: installs dependencies, builds everything, runs all tests.
# PARKBENCH_BUILD_DIR (default build) and PARKBENCH_CMAKE_ARGS tune it; CI also uses it for the
# sanitizer run. The tests are switched on whatever the build folder's cache says (scripts/run.sh
# configures the same build/ without them), and finding no test is a failure, not a pass.
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache keys on paths relative to the repository root, so a second clone (CI's fresh-clone check)
# reuses the objects of the first.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
scripts/install_deps.sh
build=${PARKBENCH_BUILD_DIR:-build}
# The Python bindings and their tests are on unless the caller passes its own CMake arguments
# (as the sanitizer run does: an ASan-built extension does not load into a plain python3).
# Parsed as shell words, so that a quoted value with spaces stays one argument.
eval "cmake_args=(${PARKBENCH_CMAKE_ARGS--DPARKBENCH_PYTHON=ON})"
# ccache only shortens rebuilds (CI's sanitizer pass, a second run); results are the same without.
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=${PARKBENCH_BUILD_TYPE:-Release} "${cmake_args[@]}" \
  -DPARKBENCH_BUILD_TESTS=ON "${launcher[@]}"
cmake --build "$build" -j "$(nproc)"
# A test binary that dies before main (a sanitizer's start-up, a static initialiser) registers no
# tests, and CTest would then run the others and pass: every binary must list at least one test.
for binary in "$build"/bin/test_*; do
  listed=$("$binary" --list-test-names-only 2>&1 | grep -c . || true)
  if [ "$listed" -eq 0 ] || "$binary" --list-test-names-only 2>&1 | grep -q "Sanitizer"; then
    echo "$binary lists no tests (it fails before main):"; "$binary" --list-test-names-only || true
    exit 1
  fi
done
status=0
ctest --test-dir "$build" --output-on-failure --no-tests=error -j "$(nproc)" ${PARKBENCH_CTEST_ARGS:-} ||
  status=$?
# Why tests were skipped (most often: the ParkBench or TPCAP data is not on this machine), one line
# per reason with its count: C++ cases print test::report_skip's marker, pytest its -rs summary.
log="$build/Testing/Temporary/LastTest.log"
if [ -f "$log" ] && grep -qE '^PARKBENCH_TEST_SKIPPED: |^SKIPPED \[' "$log"; then
  echo "Skipped, by reason (count, reason):"
  # Either kind may be absent (grep then exits 1, which pipefail would turn into a failure).
  { grep -hE '^PARKBENCH_TEST_SKIPPED: ' "$log" | sed 's/^PARKBENCH_TEST_SKIPPED: //' || true
    grep -hE '^SKIPPED \[' "$log" | sed -E 's/^SKIPPED \[[0-9]+\] [^ ]+: //' || true; } |
    sort | uniq -c
fi
exit "$status"
