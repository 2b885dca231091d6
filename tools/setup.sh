#!/usr/bin/env bash
# Installs the Debian packages fluidbed needs, and only those that are missing.
# Non-interactive; a no-op (no apt call at all) when everything is present.
# Usage: tools/setup.sh [--with-bench]   (--with-bench adds LIGGGHTS + Open MPI for tools/bench_liggghts.sh)
set -euo pipefail

packages=(
  build-essential cmake pkg-config          # toolchain (g++ 12, CMake 3.25 on Debian 12)
  libeigen3-dev nlohmann-json3-dev libspdlog-dev catch2 libhdf5-dev
  python3 python3-numpy python3-h5py python3-matplotlib   # reference generator, plots, h5 checks
  python3-paraview                          # tests/io/check_paraview.py: ParaView 5.11 reads the XDMF sidecars
  clang-format                              # tools/check_format.sh (clang-format 14 on Debian 12)
  python3-jsonschema                        # tests/case/check_json_schema.py: editors' view of the case format
)
if [[ "${1:-}" == "--with-bench" ]]; then
  packages+=(liggghts openmpi-bin time)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all ${#packages[@]} packages present" >&2
  exit 0
fi

echo "setup: installing ${missing[*]}" >&2
SUDO=""
if [[ "$(id -u)" != 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
