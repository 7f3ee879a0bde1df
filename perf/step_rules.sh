#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# Issue 22 end to end: the displacement rule (midpoint, disp_max 1e-3) against Runge-Kutta-
# Chebyshev steps (6 stages, tol 3e-3, disp_max 0.05: "rkc"; stages "auto", tol 1e-3: "auto")
# on the reference case (perf/reference.toml),
# from the same start, one run at a time, interleaved over ROUNDS rounds, THREADS threads each:
#   N = 500 from a steady state (strain 1 of the reference case, made once into WORK), strain 0.3;
#   N = 2000 from a fresh packing, strain 0.1.
# Prints steps, CG iterations per step, wall seconds and s/strain per run. Time only on a quiet
# machine (nothing else running).
#   perf/step_rules.sh [BINARY] [THREADS] [ROUNDS]      (default build/shearjam 2 2)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/shearjam} threads=${2:-2} rounds=${3:-2}
work=build/step-rules
mkdir -p "$work"
start="$PWD/$work/n500-start/checkpoint.h5"  # absolute: relative to the input otherwise
if [ ! -f "$start" ]; then
  OMP_NUM_THREADS=$threads "$bin" run perf/reference.toml --out "$work/n500-start" --force \
    > "$work/n500-start.log" 2>&1
fi
old="--set integrator.step=displacement --set integrator.disp_max=1e-3"
rkc="--set integrator.method=rkc --set integrator.stages=6 --set integrator.step=error \
--set integrator.disp_max=0.05 --set integrator.tolerance=3e-3"
auto="--set integrator.method=rkc --set integrator.stages=auto --set integrator.step=error \
--set integrator.disp_max=0.05 --set integrator.tolerance=1e-3"
report() {  # label, run directory, strain run (a configuration keeps its strain: not the summary's)
  /usr/bin/python3 - "$1" "$2" "$3" <<'PY'
import json, sys
s = json.load(open(sys.argv[2] + "/summary.json"))
print(f"{sys.argv[1]}: {s['steps']} steps, {s['cg_iterations_mean']:.1f} CG iterations/step, "
      f"{s['wall_seconds']:.1f} s, {s['wall_seconds'] / float(sys.argv[3]):.0f} s/strain, "
      f"eta_r {s['eta_r']:.4g} +- {s['eta_r_err']:.2g}")
PY
}
for round in $(seq "$rounds"); do
  for rule in old rkc auto; do
    set=${!rule}
    d="$work/n500-$rule-$round"
    # shellcheck disable=SC2086
    OMP_NUM_THREADS=$threads "$bin" run perf/reference.toml --set system.configuration="$start" \
      --set run.strain=0.3 --set run.transient_strain=0.1 $set --out "$d" --force > "$d.log" 2>&1
    report "N=500 $rule round $round ($threads threads, strain 0.3)" "$d" 0.3
    d="$work/n2000-$rule-$round"
    # shellcheck disable=SC2086
    OMP_NUM_THREADS=$threads "$bin" run perf/reference.toml --set system.N=2000 \
      --set run.strain=0.1 --set run.transient_strain=0.05 $set --out "$d" --force > "$d.log" 2>&1
    report "N=2000 $rule round $round ($threads threads, strain 0.1)" "$d" 0.1
  done
done
