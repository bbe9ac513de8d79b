#!/usr/bin/env bash
# CI check of a new user's first commands: a clone of HEAD with no ../shared beside it (so neither
# the ParkBench scenes nor the TPCAP cases, which the repository may not hold) runs the README's
# two set-up commands in their order. Both must exit 0, the tests must pass, and the cases that
# need the data must be reported as skipped, not passed or failed.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
git clone -q . "$root/parkbench"
cd "$root/parkbench"
[ ! -e ../shared ] || { echo "check_fresh_clone: $root/shared exists"; exit 1; }
unset PARKBENCH_DATA PARKBENCH_TPCAP_DATA
log="$root/log"
scripts/run.sh | tee "$log"
grep -q '^Scenarios: scenarios$' "$log" ||
  { echo "check_fresh_clone: scripts/run.sh did not run on the bundled scenarios/"; exit 1; }
scripts/test.sh | tee "$log"
grep -Eq '^100% tests passed, 0 tests failed out of [1-9]' "$log" ||
  { echo "check_fresh_clone: scripts/test.sh did not pass"; exit 1; }
grep -Eq 'needs the ParkBench scenes' "$log" ||
  { echo "check_fresh_clone: no test reported the missing ParkBench data as a skip"; exit 1; }
echo "check_fresh_clone: ok"
