#!/usr/bin/env bash
# Installs what is missing from Debian's packages and builds granpack into ./build (clang and
# libclang-rt-dev, which holds libFuzzer, are for scripts/fuzz.sh).
# Usage: scripts/setup.sh [--no-install]   (GRANPACK_WERROR=ON for warnings as errors)
set -euo pipefail
cd "$(dirname "$0")/.."
PACKAGES=(build-essential cmake pkg-config libeigen3-dev libsuitesparse-dev libhdf5-dev
          libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev libgtest-dev
          libgmock-dev libbenchmark-dev pybind11-dev python3-dev python3-numpy python3-h5py
          python3-matplotlib libpng-dev clang-format libopenmpi-dev openmpi-bin
          libopenblas0-serial clang libclang-rt-dev voro++-dev)
OPTIONAL=(lammps python3-vtk9)
if [[ "${1:-}" != "--no-install" ]]; then
  missing=()
  for p in "${PACKAGES[@]}" "${OPTIONAL[@]}"; do
    dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
  done
  if ((${#missing[@]})); then
    SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
    echo "installing: ${missing[*]}"
    $SUDO apt-get update -qq
    $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${PACKAGES[@]}"
    for p in "${OPTIONAL[@]}"; do
      $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$p" \
        || echo "optional package $p not installed: the tests that need it are skipped"
    done
  fi
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DGRANPACK_WERROR="${GRANPACK_WERROR:-OFF}" >/dev/null
cmake --build build -j"$(nproc)"
