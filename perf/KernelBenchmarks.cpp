// SPDX-License-Identifier: BSD-3-Clause
// Google Benchmark micro-benchmarks of each kernel on the issue-8 reference system
// (ReferenceCase.hpp), taken after 200 steps of start-up so that the contact network and the
// neighbor list are those of a sheared suspension. Threads: OMP_NUM_THREADS.
//   build/perf/shearjam_kernel_bench [--benchmark_filter=...] [--benchmark_format=json]
#include "BenchReference.hpp"

using namespace shearjam;
using namespace shearjam::bench;

namespace {

void BM_NeighborBuild(benchmark::State& state) {
  Reference& r = reference(static_cast<int>(state.range(0)));
  const Configuration& c = r.sim->configuration();
  NeighborList list;
  for (auto _ : state) {
    buildNeighborList(c.box, c.x, c.radius, r.params.physics.lub_cutoff, r.params.neighbor.skin,
                      list);
    Kokkos::fence();
  }
  counters(state, r);
}

void BM_PairGeometry(benchmark::State& state) {
  Reference& r = reference(static_cast<int>(state.range(0)));
  const Configuration& c = r.sim->configuration();
  for (auto _ : state) {
    computePairGeometry(c.box, c.x, c.radius, r.op.list, r.geom);
    Kokkos::fence();
  }
  counters(state, r);
}

void BM_LubricationCoefficients(benchmark::State& state) {
  Reference& r = reference(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    r.op.update(r.geom, r.params.physics.lub_cutoff, r.params.physics.lub_regularization);
    Kokkos::fence();
  }
  counters(state, r);
}

void BM_ContactUpdate(benchmark::State& state) {
  // Constrain (turn and cap the springs) and advance them by one step.
  Reference& r = reference(static_cast<int>(state.range(0)));
  const ContactLaw& law = r.sim->contactLaw();
  const View2<double>& W = r.sim->velocities();
  for (auto _ : state) {
    constrainContacts(law, r.op.list, r.geom, r.op.radius, r.contacts);
    advanceContacts(r.op.list, r.geom, r.op.radius, W, 1.0, 1e-4, r.contacts.state,
                    r.contacts.state);
    Kokkos::fence();
  }
  counters(state, r);
}

void BM_PairForces(benchmark::State& state) {
  Reference& r = reference(static_cast<int>(state.range(0)));
  const PairForceModel model = forceModel(r);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        addPairForces(model, r.op.radius, r.op.list, r.geom, r.contacts, r.forces, 0, true));
    Kokkos::fence();
  }
  counters(state, r);
}

void BM_OperatorApply(benchmark::State& state) {
  // y = R x on range(1) columns (stress control solves two at once).
  Reference& r = reference(static_cast<int>(state.range(0)));
  const int n = r.op.rows(), ncol = static_cast<int>(state.range(1));
  View2<double> x("bench::x", n, ncol), y("bench::y", n, ncol);
  Kokkos::deep_copy(x, 1.0);
  for (auto _ : state) {
    r.op.apply(x, y);
    Kokkos::fence();
  }
  counters(state, r);
}

// range(1): 0 block Jacobi, 1 symmetric Gauss–Seidel, 2 DILU.
void BM_PreconditionerUpdate(benchmark::State& state) {
  Reference& r = reference(static_cast<int>(state.range(0)));
  Preconditioner& m = r.precond[state.range(1)];
  for (auto _ : state) {
    m.update(r.op);
    Kokkos::fence();
  }
  counters(state, r);
  state.SetLabel(Preconditioner::name(m.kind()));
}

void BM_PreconditionerApply(benchmark::State& state) {
  // z = M⁻¹ r on two columns, as in a stress-controlled solve.
  Reference& r = reference(static_cast<int>(state.range(0)));
  const Preconditioner& m = r.precond[state.range(1)];
  const int n = r.op.rows();
  View2<double> rhs("bench::r", n, 2), z("bench::z", n, 2);
  Kokkos::deep_copy(rhs, 1.0);
  for (auto _ : state) {
    m.apply(rhs, z);
    Kokkos::fence();
  }
  counters(state, r);
  state.counters["classes"] = m.classes();
  state.SetLabel(Preconditioner::name(m.kind()));
}

void BM_PcgSolve(benchmark::State& state) {
  // One solve of R x = b (unit-rate forcing) from x = 0 to the run's tolerance; range(2) = 1:
  // by Eisenstat's trick (Gauss–Seidel/DILU only), 0: textbook PCG.
  Reference& r = reference(static_cast<int>(state.range(0)));
  const Preconditioner& m = r.precond[state.range(1)];
  const bool split = state.range(2) == 1;
  const double tol = r.params.solver.tolerance;
  const int cap = static_cast<int>(r.params.solver.max_iterations);
  int iterations = 0;
  for (auto _ : state) {
    Kokkos::deep_copy(r.x, 0.0);
    const CgResult cg = split ? m.solve(r.op, r.b, r.x, tol, cap, r.work)
                              : conjugateGradient(r.op, m, r.b, r.x, tol, cap, r.work);
    iterations = cg.iterations;
  }
  counters(state, r);
  state.counters["cg_iterations"] = iterations;
  state.SetLabel(std::string(Preconditioner::name(m.kind())) + (split ? " Eisenstat" : ""));
}

void BM_SplitSolve(benchmark::State& state) {
  // One DILU split solve of R x = b from x = 0 to the run's tolerance by column mode range(1):
  // 0 threads (one column per thread: here one, in the calling thread), 1 team, 2 sequential.
  Reference& r = reference(static_cast<int>(state.range(0)));
  const Preconditioner& m = r.byColumns[state.range(1)];
  int iterations = 0;
  for (auto _ : state) {
    Kokkos::deep_copy(r.x, 0.0);
    iterations = m.solve(r.op, r.b, r.x, r.params.solver.tolerance,
                         static_cast<int>(r.params.solver.max_iterations), r.work)
                     .iterations;
  }
  counters(state, r);
  state.counters["cg_iterations"] = iterations;
  state.counters["us_per_iteration"] =
      benchmark::Counter(static_cast<double>(iterations) * state.iterations() * 1e-6,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["classes"] = m.classes();
  state.SetLabel(Preconditioner::name(m.columnSolve()));
}

void BM_Stress(benchmark::State& state) {
  Reference& r = reference(static_cast<int>(state.range(0)));
  // The hydrodynamic part (the pair terms' virials come with their forces: BM_PairForces).
  HydroStressSum sum;
  sum.radius = r.op.radius, sum.list = r.op.list, sum.geom = r.geom, sum.lub = r.op.pairs;
  sum.W = r.x, sum.column = 0, sum.rate = 1, sum.sixPiEta = 1;
  for (auto _ : state) benchmark::DoNotOptimize(computeStress(sum));
  counters(state, r);
}

void BM_Step(benchmark::State& state) {
  // One whole midpoint step (two stress-controlled solves) of the reference run.
  Reference& r = reference(static_cast<int>(state.range(0)));
  long cg = 0, steps = 0;
  for (auto _ : state) {
    cg += r.sim->step().cgIterations;
    ++steps;
  }
  counters(state, r);
  state.counters["cg_iterations/step"] = static_cast<double>(cg) / steps;
}

}  // namespace

BENCHMARK(BM_NeighborBuild)->Arg(500)->Arg(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PairGeometry)->Arg(500)->Arg(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LubricationCoefficients)->Arg(500)->Arg(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ContactUpdate)->Arg(500)->Arg(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PairForces)->Arg(500)->Arg(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OperatorApply)->ArgsProduct({{500, 2000}, {1, 2}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PreconditionerUpdate)
    ->ArgsProduct({{500, 2000}, {0, 1, 2}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PreconditionerApply)
    ->ArgsProduct({{500, 2000}, {0, 1, 2}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PcgSolve)
    ->ArgsProduct({{500, 2000}, {0, 1, 2}, {0}})
    ->ArgsProduct({{500, 2000}, {1, 2}, {1}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SplitSolve)->ArgsProduct({{500, 2000}, {0, 1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Stress)->Arg(500)->Arg(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step)->Arg(500)->Arg(2000)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  setenv("OMP_PROC_BIND", "false", 0);
  Kokkos::ScopeGuard kokkos(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
