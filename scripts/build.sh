#!/usr/bin/env bash
# Installs dependencies (cached) and builds shearjam into build/ (Release). Extra args go to CMake,
# e.g. scripts/build.sh -DKokkos_ROOT=/opt/kokkos-4.3-cuda
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >build.configure.log 2>&1 \
  || { cat build.configure.log; exit 1; }
cmake --build build -j "${JOBS:-$(nproc)}"
