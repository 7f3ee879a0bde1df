#pragma once
/// \file SolverTraits.hpp
/// What perf/ measured best per backend (perf/NOTES.md), in one place: the choices that
/// "auto" settings resolve to.
#include "Spaces.hpp"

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
  /// Gauss–Seidel sweep order: on host threads one domain interior per thread, swept
  /// sequentially, then the colored interface (a fully multicolor sweep at N ~ 10³ ran slower
  /// on 2 threads than on 1); on GPUs 0, i.e. everything colored.
  static int sweepDomains() {
    return Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Space::memory_space>::accessible
               ? Space().concurrency()
               : 0;
  }
  /// On host spaces a thread per column (its solve in that thread, no launches) on one thread
  /// or when the threads' domains would hold fewer than kDomainParticles particles each, else
  /// one column after the other on every thread's domain. Measured on 2 threads
  /// (perf/NOTES.md, sixth session), s/strain threads against sequential: N = 500 40 against
  /// 104, N = 2000 271 against 425, N = 4000 517 against 364, N = 32000 4662 against 3454
  /// (column A, solved around the last rate, takes a few iterations: a thread per column
  /// leaves one thread idle). GPUs: fused (not measured there).
  static constexpr int kDomainParticles = 2000;
  static ColumnSolve columnSolve(int particles) {
    const int threads = sweepDomains();
    if (threads == 0) return ColumnSolve::Fused;
    return threads == 1 || particles < kDomainParticles * threads ? ColumnSolve::Threads
                                                                  : ColumnSolve::Sequential;
  }
};

}  // namespace shearjam
