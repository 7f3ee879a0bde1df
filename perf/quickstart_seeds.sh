#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# Issue 35: the quick start's answer from several seeds. Runs inputs/quickstart.toml (with
# any --set given after the seeds' "--") once per seed, one at a time, and prints per seed
# eta_r, its error, the steady verdict, the run's wall seconds (summary.json) and the whole
# command's (start-up and run.png included). Time only on a quiet machine.
#   perf/quickstart_seeds.sh [SEED ...] [-- --set key=value ...]     (default seeds 1 2 3)
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=() extra=()
while [ $# -gt 0 ] && [ "$1" != -- ]; do seeds+=("$1"); shift; done
[ $# -gt 0 ] && shift && extra=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3)
work=build/quickstart-seeds
mkdir -p "$work"
printf '%-5s %-9s %-8s %-7s %-8s %-9s %s\n' seed eta_r err steady run_s command_s reason
for s in "${seeds[@]}"; do
  start=$(date +%s.%N)
  ./build/shearjam run inputs/quickstart.toml --set system.seed="$s" "${extra[@]}" \
    --out "$work/seed$s" --force >"$work/seed$s.log" 2>&1
  end=$(date +%s.%N)
  /usr/bin/python3 - "$work/seed$s/summary.json" "$s" "$start" "$end" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]:<5} {r['eta_r']:<9.4g} {r['eta_r_err']:<8.2g} {str(r['steady']):<7} "
      f"{r['wall_seconds']:<8.1f} {float(sys.argv[4]) - float(sys.argv[3]):<9.1f} "
      f"{r['steady_reason']}")
PY
done
