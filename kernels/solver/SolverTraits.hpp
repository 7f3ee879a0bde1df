// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file SolverTraits.hpp
/// What perf/ measured best per backend (perf/NOTES.md), in one place: the choices that
/// "auto" settings resolve to.
#include "core/Spaces.hpp"

namespace shearjam {

enum class PreconditionerKind { BlockJacobi, SymmetricGaussSeidel, Dilu };

/// How a split PCG solve treats several right-hand sides (solver.columns):
///  - Fused: every kernel serves all columns (one pass over the matrix for all);
///  - Sequential: one solve per column, each on the whole space, each stopping at its own
///    convergence (a fused solve sweeps converged columns until the last one converges);
///  - Threads: one column per host thread, swept in that thread over one domain (no barrier
///    inside a solve; host memory only);
///  - Team: every host thread on each column in turn, one per pipelined domain, all in one
///    launch (host memory only).
enum class ColumnSolve { Fused, Sequential, Threads, Team };

template <class Space>
struct SolverTraits {
  static constexpr PreconditionerKind preconditioner = PreconditionerKind::Dilu;
  /// Gauss–Seidel/DILU PCG by Eisenstat's trick (EisenstatCg.hpp): no operator pass.
  static constexpr bool split = true;
  /// Gauss–Seidel sweep order: on host threads one domain per thread (swept sequentially,
  /// then the colored interface; or pipelined: ColumnSolve::Team), on GPUs 0, i.e. everything
  /// colored.
  static int sweepDomains() {
    return Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Space::memory_space>::accessible
               ? Space().concurrency()
               : 0;
  }
  /// On host spaces a thread per column (its solve in that thread, no launches) on one thread
  /// or when the threads' domains would hold fewer than kDomainParticles particles each, else
  /// every thread on each column over pipelined domains (Team). Measured on 2 threads
  /// (perf/NOTES.md, seventh session), s/strain, threads against team against sequential
  /// columns over domains with a colored interface: N = 500 41–44 against 50–52, N = 2000 274
  /// against 328 against 531, N = 4000 448–455 against 289–392 against 437–563, N = 32000 –
  /// against 2617–3762 against 3380–4193 (column A, solved around the last rate, takes a few
  /// iterations: a thread per column leaves one thread idle; at small N the pipelined domains
  /// pass most rows between the cores). GPUs: fused (not measured there).
  static constexpr int kDomainParticles = 2000;
  static ColumnSolve columnSolve(int particles) {
    const int threads = sweepDomains();
    if (threads == 0) return ColumnSolve::Fused;
    return threads == 1 || particles < kDomainParticles * threads ? ColumnSolve::Threads
                                                                  : ColumnSolve::Team;
  }
};

}  // namespace shearjam
