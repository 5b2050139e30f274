#!/usr/bin/env bash
# Installs what bearingsim needs to build, test and plot, from Debian 12's packages.
#   --paraview  also ParaView's Python modules (python3-paraview, ~140 MB to download, ~800 MB
#               installed), for the test that opens every run folder in ParaView's own readers
#               (output.results_xdmf_opens_in_paraview; skipped without them). CI uses it.
set -euo pipefail
with_paraview=0
for arg in "$@"; do
  case "$arg" in
    --paraview) with_paraview=1 ;;
    *) echo "install-deps.sh: unknown option '$arg' (known: --paraview)" >&2; exit 2 ;;
  esac
done
packages=(
  build-essential cmake pkg-config clang-format
  libeigen3-dev libsundials-dev libhdf5-dev libngspice0-dev ngspice
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libgtest-dev
  python3 python3-matplotlib python3-h5py python3-numpy help2man
  pybind11-dev python3-dev python3-pytest
  libopenmpi-dev openmpi-bin
)
((with_paraview)) && packages+=(python3-paraview)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
