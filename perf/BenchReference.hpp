// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file BenchReference.hpp
/// The issue-8 reference state the kernel benchmarks share (ReferenceCase.hpp), taken after 200
/// steps of start-up so that the contact network and the neighbor list are those of a sheared
/// suspension; built once per N and cleared before Kokkos finalizes.
#include <benchmark/benchmark.h>

#include <Kokkos_Core.hpp>
#include <map>
#include <memory>

#include "ReferenceCase.hpp"
#include "observables/Stress.hpp"
#include "physics/ContactRecords.hpp"
#include "physics/PairForces.hpp"
#include "physics/ResistanceOperator.hpp"
#include "sim/Simulation.hpp"
#include "solver/ConjugateGradient.hpp"
#include "solver/Preconditioner.hpp"

namespace shearjam::bench {

/// The reference state at N particles, with its own operator and work arrays (built once).
struct Reference {
  Params params;
  std::unique_ptr<Simulation> sim;
  PairGeometries geom;
  ResistanceOperator op;
  Preconditioner precond[3] = {Preconditioner(PreconditionerKind::BlockJacobi),
                               Preconditioner(PreconditionerKind::SymmetricGaussSeidel),
                               Preconditioner(PreconditionerKind::Dilu)};
  /// DILU split solves by column mode: a thread per column (one domain), every thread on each
  /// column (pipelined domains), one column after the other (domains and a colored interface).
  Preconditioner byColumns[3];
  CgWorkspace work;
  View2<double> b, x;
  View2<double> forces;  ///< the pair forces' right-hand side
  ContactHistory contacts;

  explicit Reference(int N) : params(referenceParams(N)) {
    sim = std::make_unique<Simulation>(params, generatePacking(params.system));
    for (int k = 0; k < 200; ++k) sim->step();
    const Configuration& c = sim->configuration();
    op.radius = c.radius;
    op.sixPiEta = 1;
    op.list = sim->neighborList();
    computePairGeometry(c.box, c.x, c.radius, op.list, geom);
    op.update(geom, params.physics.lub_cutoff, params.physics.lub_regularization);
    for (auto& m : precond) m.update(op);
    const ColumnSolve modes[3] = {ColumnSolve::Threads, ColumnSolve::Team, ColumnSolve::Sequential};
    for (int k = 0; k < 3; ++k) byColumns[k].setColumnSolve(modes[k]), byColumns[k].update(op);
    b = View2<double>("bench::b", 6 * N, 1);
    x = View2<double>("bench::x", 6 * N, 1);
    op.affineForcing(geom, 1.0, b, 0);
    forces = View2<double>("bench::forces", 6 * N, 1);
    contacts.state = ContactStates("bench::state", sim->contacts().state.extent(0));
    Kokkos::deep_copy(contacts.state, sim->contacts().state);
    contacts.mirror = sim->contacts().mirror;
  }
};

/// Built once per N; cleared before Kokkos finalizes.
inline std::map<int, std::unique_ptr<Reference>> cache;

inline Reference& reference(int N) {
  if (cache.empty()) Kokkos::push_finalize_hook([] { cache.clear(); });
  auto& r = cache[N];
  if (!r) r = std::make_unique<Reference>(N);
  return *r;
}

inline PairForceModel forceModel(const Reference& r) {
  PairForceModel model;
  model.repulsion.F0 = r.params.physics.F0;
  model.repulsion.debyeLength = r.params.physics.debye_length;
  model.repulsion.xiMax = r.params.physics.lub_cutoff, model.contact = r.sim->contactLaw();
  return model;
}

/// A multi-vector with every entry different (so that a wrong block, row or column shows).
inline View2<double> testVector(int n, int ncol = 1) {
  View2<double> x("bench::x", n, ncol);
  Kokkos::parallel_for(
      "bench::testVector", RangePolicy(0, n), KOKKOS_LAMBDA(const int k) {
        for (int c = 0; c < ncol; ++c) x(k, c) = math::sin(0.37 * k + 0.1 + c);
      });
  return x;
}

inline void counters(benchmark::State& state, const Reference& r) {
  const double N = static_cast<double>(r.op.radius.extent(0));
  state.counters["N"] = N;
  state.counters["entries"] = r.op.list.pairs;
  state.counters["particles/s"] =
      benchmark::Counter(N, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace shearjam::bench
