#!/usr/bin/env bash
# Installs the Debian 12 packages parkbench builds with. Does nothing when they are all present.
set -euo pipefail
# clang-14 + libclang-rt-14-dev: the libFuzzer targets of fuzz/ (scripts/fuzz.sh).
packages=(build-essential cmake libeigen3-dev libboost-dev nlohmann-json3-dev catch2
          libspdlog-dev libbenchmark-dev ccache
          libcli11-dev  # the command-line tools' argument parsing (src/tools/)
          pybind11-dev python3-dev python3-numpy python3-pytest  # the Python bindings
          clang-14 libclang-rt-14-dev  # the libFuzzer fuzzers (fuzz/, scripts/fuzz.sh)
          clang-format-14  # the formatting check (scripts/check_format.sh, .clang-format)
          libompl-dev  # optional: the ompl_* planners (PARKBENCH_WITH_OMPL)
          libopenmpi-dev openmpi-bin)  # optional: data-parallel training over MPI (PARKBENCH_MPI)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "install_deps: installing ${missing[*]}"
$sudo apt-get update
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
