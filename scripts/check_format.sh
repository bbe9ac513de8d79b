#!/usr/bin/env bash
# CI's formatting check: every tracked C++ file is as clang-format 14 (Debian 12's) formats it
# with the repository's .clang-format. To fix: git ls-files '*.cpp' '*.hpp' | xargs clang-format-14 -i
set -euo pipefail
cd "$(dirname "$0")/.."
format=$(command -v clang-format-14 || command -v clang-format || true)
[ -n "$format" ] || { echo "check_format: clang-format-14 is not installed (scripts/install_deps.sh)"; exit 1; }
git ls-files -z '*.cpp' '*.hpp' '*.h' | xargs -0 "$format" --dry-run -Werror
echo "check_format: $(git ls-files '*.cpp' '*.hpp' '*.h' | wc -l) files formatted"
