#!/usr/bin/env bash
# The repository says what is true now: no reference to a numbered work session, issue or item
# ("session" / "issue" / "item" followed by a number, "issue-N", "issues #N"), which a reader
# cannot open.
# History lives in git log. A link to another project's issue is written as its full URL, which
# this check does not match. Run by .ci/run; exits 1 listing every match.
set -euo pipefail
cd "$(dirname "$0")/.."
pattern='\b(session|issue|item)s?[ -]#?[0-9]+'
# Text files only (-I), tracked ones, URLs taken out of each line before matching.
matches=$(git ls-files -z | xargs -0 grep -nIiE "$pattern" 2>/dev/null |
  sed -E 's#https?://[^ )>`]*##g' | grep -iE "^[^:]+:[0-9]+:.*$pattern" || true)
if [ -n "$matches" ]; then
  echo "check_references: numbered sessions, issues or items (say what is meant instead):"
  echo "$matches"
  exit 1
fi
echo "check_references: ok ($(git ls-files | wc -l) files)"
