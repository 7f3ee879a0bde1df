#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs, builds and runs the quick-start input: prints eta_r with its steady verdict once,
# draws run.png (eta_r and Z against strain) and says where the output went.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=${1:-runs/quickstart}
./build/shearjam run inputs/quickstart.toml --out "$out" --force
