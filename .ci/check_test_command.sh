#!/usr/bin/env bash
# CI check of the README's two set-up commands in their order scripts/run.sh
# configures build/ without the tests; scripts/test.sh afterwards must still build and run them,
# and must fail when it finds no test. Cheap on a built tree: one label of tests is run.
set -euo pipefail
cd "$(dirname "$0")/.."
PARKBENCH_CONFIGURE_ONLY=1 scripts/run.sh
grep -q '^PARKBENCH_BUILD_TESTS:BOOL=OFF' build/CMakeCache.txt  # the trap is set
log=$(mktemp)
trap 'rm -f "$log"' EXIT
PARKBENCH_CTEST_ARGS="-L core" scripts/test.sh | tee "$log"
grep -Eq '100% tests passed, 0 tests failed out of [1-9]' "$log" ||
  { echo "check_test_command: scripts/test.sh ran no test after scripts/run.sh"; exit 1; }
if PARKBENCH_CTEST_ARGS="-R ^no_such_test$" scripts/test.sh >"$log" 2>&1; then
  echo "check_test_command: scripts/test.sh passed although it found no test"
  exit 1
fi
grep -q 'No tests were found' "$log"
echo "check_test_command: ok"
