#!/usr/bin/env bash
# Downloads a data set parkbench is measured on but does not ship, from its public repository at a
# pinned commit, checks it, and copies it to TARGET_DIR:
#
#   scripts/download_data.sh parkbench [TARGET_DIR]   (default: data/parkbench/rear_in)
#   scripts/download_data.sh tpcap [TARGET_DIR]       (default: data/tpcap)
#
# parkbench: the ParkBench rear-in scenarios (51 JSON files) of
#   dqm5rtfg9b-collab/Constrained_Parking_Scenarios. Licensed CC-BY-NC-4.0 (academic research and
#   education, attribution required, no commercial use). The default is the first folder every
#   tool and the generalisation suite look in (after $PARKBENCH_DATA); for another TARGET_DIR,
#   point them at it with PARKBENCH_DATA=TARGET_DIR.
# tpcap: the 20 TPCAP 2022 benchmark cases (Case1.csv .. Case20.csv, the preliminary round of the
#   Trajectory Planning Competition of Automated Parking), folder BenchmarkCases/ of
#   libai1943/TPCAP_demo_Python, checked against their SHA-256 sums. BSD-2-Clause, "Copyright (c)
#   2022, Bai Li"; the repository's LICENSE is copied next to them and must stay with any
#   redistribution. Every tool reads the folder: parkbench_eval --scenarios TARGET_DIR. Please cite
#   B. Li et al., "Online Competition of Trajectory Planning for Automated Parking", IEEE T-IV
#   8(1):16-21, 2023, doi 10.1109/TIV.2022.3228963.
#
# Neither is part of parkbench; neither may be committed (/data/ is ignored).
set -euo pipefail

usage="usage: scripts/download_data.sh parkbench|tpcap [TARGET_DIR]"
set_name=${1:-}
case $set_name in
parkbench) target=${2:-data/parkbench/rear_in} ;;
tpcap) target=${2:-data/tpcap} ;;
-h | --help)
  sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'
  exit 0
  ;;
*)
  echo "$usage" >&2
  exit 2
  ;;
esac
me="download_data $set_name"

# The tpcap files keep their CRLF endings; these sums are of the bytes as published.
sums="51cfce3551a68ec9bb8e6df0f7550e6c8c36292103dd2f6be4648308eef498b1  Case1.csv
179cad93ce265dd68397a6b49d5e73bab9a105595d3112bffcacb7e9aa760c74  Case2.csv
a930a6531dc2347f70c1d1fec39376904fa2fbd38a4d9f94d32980c921efa432  Case3.csv
d26ac5a404ff67c1d16320418c88f819d1006653bc61354e125cdbb5002b1290  Case4.csv
d70e6b11b1e2cf9ee1a57b0c549c30cc3568621a55bc64bf418958f00e526e96  Case5.csv
25978361b84d909f3abdd8e732dbd694c8dd416b72038bfdee4dfb94013ea4cb  Case6.csv
e7ec72e0c7c613f03c87b2f74349f6e22f618be65b23be82228332c48eec35e5  Case7.csv
f732e7cfe283916fdd7db7db9df91036659ea4abae919cabf6ca522dd5aeec34  Case8.csv
8d9d69fd777dcba0cc8248476a5271368f8a7931c130488da91591c9a55fb36e  Case9.csv
9ae233b3b0d7d136f361fb50934144cfc54508f2bdf2177c9029d1fea681e930  Case10.csv
94526303313052546327927cc97a7d9986fedefb50d86eed1e70f6508ba7ae54  Case11.csv
28392533ff9707791d11d42ec13e060df074b6ce13c96149a8e2df07b507f576  Case12.csv
55568c9169711e3bc4cdbbac54f3660835815fb749ffa86f445d18783124d033  Case13.csv
a26edc67d72095f073c05ded53a4fbe21e5624d984bcde45cd12541bf42bd26d  Case14.csv
99c4a88f515a13d38a2743d6f079b1ab1fa4e1e93ac8a88752345c45c9ca6fde  Case15.csv
a059e27b55112133ed4a2c3d495c89434cb20e365c6f4aa2f595485e471dbd98  Case16.csv
86465e0e7403c85d392a613ce333270d669852b037c0a6403abb689008e750eb  Case17.csv
b6327af8f64e5ec2cffce8ac8cdaaf0fbac1e363c81b8637739265455ca15bfd  Case18.csv
89d79497e1e7f7716612211150f26b03d486ae98e8188b35027fee009c0cb47c  Case19.csv
e8bfb433d3d2f2f19f2134983fb78765009132715c05a06aac00589e55716555  Case20.csv"

fetch() { # fetch URL FILE
  if command -v curl >/dev/null; then
    curl --fail --location --silent --show-error --retry 3 -o "$2" "$1"
  elif command -v wget >/dev/null; then
    wget --quiet --tries=3 -O "$2" "$1"
  else
    echo "$me: curl or wget is required" >&2
    return 1
  fi
}
# Downloads REPO at COMMIT and unpacks it into $work; the tarball's top folder is <name>-<commit>/.
work=""
trap '[ -z "$work" ] || rm -rf "$work"' EXIT
fetch_repo() { # REPO COMMIT
  command -v tar >/dev/null || { echo "$me: tar is required" >&2; exit 1; }
  work=$(mktemp -d)
  echo "$me: fetching $1@${2:0:12}"
  fetch "https://codeload.github.com/$1/tar.gz/$2" "$work/archive.tar.gz"
  tar -xzf "$work/archive.tar.gz" -C "$work"
}

parkbench() {
  local expected=51 have source_dir count f
  if [ -d "$target" ]; then
    have=$(find "$target" -maxdepth 1 -name '*.json' | wc -l)
    if [ "$have" -eq "$expected" ]; then
      echo "$me: $target already holds $expected json files"
      return 0
    fi
  fi
  fetch_repo dqm5rtfg9b-collab/Constrained_Parking_Scenarios 20b94635bb134918651fe0e5e117cd94a5b81037
  source_dir=$(find "$work" -mindepth 2 -maxdepth 2 -type d -name rear_in | head -n 1)
  if [ -z "$source_dir" ]; then
    echo "$me: no rear_in/ folder in the archive" >&2
    exit 1
  fi
  count=$(find "$source_dir" -maxdepth 1 -name '*.json' | wc -l)
  if [ "$count" -ne "$expected" ]; then
    echo "$me: expected $expected json files in rear_in/, found $count" >&2
    exit 1
  fi
  # Every file must at least be a JSON object with the Frames key.
  for f in "$source_dir"/*.json; do
    if ! grep -q '"Frames"' "$f"; then
      echo "$me: $(basename "$f") does not look like a ParkBench scenario" >&2
      exit 1
    fi
  done
  mkdir -p "$target"
  cp "$source_dir"/*.json "$target"/
  echo "$me: $count files in $target (CC-BY-NC-4.0; see the repository's LICENSE)"
  if [ "$target" = "data/parkbench/rear_in" ]; then
    # The first place the tools and the generalisation suite look (after $PARKBENCH_DATA).
    echo "$me: the tools and the suite read $target when run from the repository root; elsewhere set PARKBENCH_DATA=$(cd "$target" && pwd)"
  else
    echo "$me: use them with PARKBENCH_DATA=$target"
  fi
}

tpcap() {
  local top source_dir i
  command -v sha256sum >/dev/null || { echo "$me: sha256sum is required" >&2; exit 1; }
  if [ -d "$target" ] && (cd "$target" && echo "$sums" | sha256sum --check --status 2>/dev/null); then
    echo "$me: $target already holds the 20 cases"
    return 0
  fi
  fetch_repo libai1943/TPCAP_demo_Python e201f9d215b7f5de5a1e3aeb90b3bcb46164c4bf
  top=$(find "$work" -mindepth 1 -maxdepth 1 -type d | head -n 1)
  source_dir="$top/BenchmarkCases"
  if [ ! -d "$source_dir" ]; then
    echo "$me: no BenchmarkCases/ folder in the archive" >&2
    exit 1
  fi
  if ! (cd "$source_dir" && echo "$sums" | sha256sum --check --quiet); then
    echo "$me: the cases in the archive do not match the pinned SHA-256 sums" >&2
    exit 1
  fi
  if [ ! -f "$top/LICENSE" ]; then
    echo "$me: the archive has no LICENSE (BSD-2-Clause expected)" >&2
    exit 1
  fi
  mkdir -p "$target"
  for i in $(seq 1 20); do cp "$source_dir/Case$i.csv" "$target"/; done
  cp "$top/LICENSE" "$target/LICENSE"
  echo "$me: 20 cases in $target (BSD-2-Clause, Copyright (c) 2022, Bai Li; see LICENSE)"
  if [ "$target" = "data/tpcap" ]; then
    # The first place the generalisation suite looks for its tpcap set (after $PARKBENCH_TPCAP_DATA).
    echo "$me: the suite reads $target when run from the repository root; elsewhere set PARKBENCH_TPCAP_DATA=$(cd "$target" && pwd); one folder: parkbench_eval --scenarios $target"
  else
    echo "$me: use them with parkbench_eval --scenarios $target, in the suite with PARKBENCH_TPCAP_DATA=$target"
  fi
}

"$set_name"
