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
///    inside a solve; host memory only).
enum class ColumnSolve { Fused, Sequential, Threads };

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
  /// On host spaces a thread per column (its solve in that thread, no launches) when every
  /// thread has a column of its own, or on one thread, or when the threads' domains would hold
  /// fewer than kDomainParticles particles each; else one column after the other on every
  /// thread's domain. Measured on 2 threads with 2 columns (perf/NOTES.md, sixth session):
  /// threads against sequential 499 against 707 s/strain at N = 4000, 3403 against 3925 at
  /// 16000, 4680 against 4822 at 32000; at N = 500, 44 s/strain against 92 fused. GPUs: fused
  /// (not measured there).
  static constexpr int kDomainParticles = 2000;
  static ColumnSolve columnSolve(int particles, int columns) {
    const int threads = sweepDomains();
    if (threads == 0) return ColumnSolve::Fused;
    return threads <= columns || particles < kDomainParticles * threads ? ColumnSolve::Threads
                                                                        : ColumnSolve::Sequential;
  }
};

}  // namespace shearjam
