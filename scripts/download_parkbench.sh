#!/usr/bin/env bash
# Downloads the ParkBench rear-in scenarios (51 JSON files) from the public repository
# dqm5rtfg9b-collab/Constrained_Parking_Scenarios at a pinned commit.
#
#   scripts/download_parkbench.sh [TARGET_DIR]     (default: data/parkbench/rear_in)
#
# The data is licensed CC-BY-NC-4.0 (academic research and education, attribution required, no
# commercial use); it is not part of parkbench and must not be committed (/data/ is ignored).
# The default is the first folder every tool and the generalisation suite look in (after
# $PARKBENCH_DATA); for another TARGET_DIR, point them at it with PARKBENCH_DATA=TARGET_DIR.
set -euo pipefail

repo="dqm5rtfg9b-collab/Constrained_Parking_Scenarios"
commit="20b94635bb134918651fe0e5e117cd94a5b81037"
expected=51
target="${1:-data/parkbench/rear_in}"

if [ -d "$target" ]; then
  have=$(find "$target" -maxdepth 1 -name '*.json' | wc -l)
  if [ "$have" -eq "$expected" ]; then
    echo "download_parkbench: $target already holds $expected json files"
    exit 0
  fi
fi

command -v tar > /dev/null || { echo "download_parkbench: tar is required" >&2; exit 1; }
fetch() {  # fetch URL FILE
  if command -v curl > /dev/null; then
    curl --fail --location --silent --show-error --retry 3 -o "$2" "$1"
  elif command -v wget > /dev/null; then
    wget --quiet --tries=3 -O "$2" "$1"
  else
    echo "download_parkbench: curl or wget is required" >&2
    return 1
  fi
}

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

url="https://codeload.github.com/${repo}/tar.gz/${commit}"
echo "download_parkbench: fetching ${repo}@${commit:0:12}"
fetch "$url" "$work/archive.tar.gz"
tar -xzf "$work/archive.tar.gz" -C "$work"

# The tarball's top folder is <name>-<commit>/.
source_dir=$(find "$work" -mindepth 2 -maxdepth 2 -type d -name rear_in | head -n 1)
if [ -z "$source_dir" ]; then
  echo "download_parkbench: no rear_in/ folder in the archive" >&2
  exit 1
fi
count=$(find "$source_dir" -maxdepth 1 -name '*.json' | wc -l)
if [ "$count" -ne "$expected" ]; then
  echo "download_parkbench: expected $expected json files in rear_in/, found $count" >&2
  exit 1
fi
# Every file must at least be a JSON object with the Frames key.
for f in "$source_dir"/*.json; do
  if ! grep -q '"Frames"' "$f"; then
    echo "download_parkbench: $(basename "$f") does not look like a ParkBench scenario" >&2
    exit 1
  fi
done

mkdir -p "$target"
cp "$source_dir"/*.json "$target"/
echo "download_parkbench: $count files in $target (CC-BY-NC-4.0; see the repository's LICENSE)"
if [ "$target" = "data/parkbench/rear_in" ]; then
  # The first place the tools and the generalisation suite look (after $PARKBENCH_DATA).
  echo "download_parkbench: the tools and the suite read $target when run from the repository root; elsewhere set PARKBENCH_DATA=$(cd "$target" && pwd)"
else
  echo "download_parkbench: use them with PARKBENCH_DATA=$target"
fi
