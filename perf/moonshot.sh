#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# Issue 22's moonshot: the wall time of a flow curve at N = 2000, phi = 0.45, {mu_s, mu_r} =
# {MU_S, MU_R} (default {1, 0}; issue 34's rolling one is {1, 0.5}; inputs/stress_phi045.toml),
# 10 stresses sigma/sigma0 from 0.1 to 100 (log-spaced), STRAIN strain units each (5 for the
# moonshot; less to probe the cost per stress), stepped with METHOD's own step rule (rkc: the
# default, stages "auto", tol 1e-3; euler or midpoint: the displacement rule at disp_max 1e-3,
# the old default), as a sweep over RANKS MPI ranks of one
# thread each. Prints each point's steps, CG iterations per step and s/strain, and the sweep's
# wall time. Time only on a quiet machine (nothing else running).
#   perf/moonshot.sh [BINARY] [STRAIN] [RANKS] [METHOD] [MU_S] [MU_R]
#     (default build/shearjam 5 2 rkc 1 0)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$(realpath "${1:-build/shearjam}") strain=${2:-5} ranks=${3:-2} method=${4:-rkc}
mu_s=${5:-1.0} mu_r=${6:-0.0}
work=build/moonshot-$method-$strain-mu$mu_s-$mu_r
mkdir -p "$work"
cat >"$work/moonshot.toml" <<EOF
base = "$PWD/inputs/stress_phi045.toml"
[set]
"integrator.method" = "$method"   # its own step rule follows (rkc: the default's)
"physics.mu_s" = $mu_s
"physics.mu_r" = $mu_r
"run.strain" = $strain
"run.transient_strain" = $(/usr/bin/python3 -c "print(min(1.0, $strain / 3))")
[vary]
# Largest first: the ranks take points in this order, and the highest stresses cost most
# (longest processing time first: the last point no longer runs alone for its last ~15 min;
# session 32 predicted 50 min instead of 59 for the rolling curve: not yet measured).
"shear.stress" = [100.0, 46.42, 21.54, 10.0, 4.642, 2.154, 1.0, 0.4642, 0.2154, 0.1]
EOF
start=$(date +%s.%N)
OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
  mpirun -np "$ranks" --oversubscribe "$bin" sweep "$work/moonshot.toml" --out "$work/out" --force \
  >"$work/sweep.log" 2>&1
end=$(date +%s.%N)
/usr/bin/python3 - "$work/out" "$start" "$end" "$ranks" <<'PY'
import glob, json, os, sys
out, start, end, ranks = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
total = 0.0
for path in sorted(glob.glob(os.path.join(out, "*", "summary.json")),
                   key=lambda p: json.load(open(p))["input"]["shear"]["stress"]):
    s = json.load(open(path))
    total += s["wall_seconds"]
    print(f"sigma {s['input']['shear']['stress']:g}: {s['steps']} steps, "
          f"{s['cg_iterations_mean']:.1f} CG iterations/step, {s['wall_seconds']:.0f} s, "
          f"{s['wall_seconds'] / s['strain']:.0f} s/strain, eta_r {s['eta_r']:.4g}"
          f"{' (jammed)' if s.get('jammed') else ''}")
print(f"sweep: {end - start:.0f} s wall on {ranks} ranks ({total:.0f} s of runs)")
PY
