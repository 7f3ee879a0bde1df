#pragma once
/// \file SolverTraits.hpp
/// What perf/ measured best per backend (perf/NOTES.md), in one place: the choices that
/// "auto" settings resolve to.
#include "Spaces.hpp"

namespace shearjam {

enum class PreconditionerKind { BlockJacobi, SymmetricGaussSeidel, Dilu };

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
  /// Split solves with several right-hand sides, on host threads below kByColumnsBelow
  /// particles: one column per thread, each swept sequentially (Preconditioner::setByColumns).
  /// Small systems have too few rows per thread for domains (their interface is most of the
  /// particles); large ones stream the matrix once per column per thread.
  static constexpr int kByColumnsBelow = 8000;
  static bool byColumns(int particles, int columns) {
    return sweepDomains() > 1 && columns > 1 && particles < kByColumnsBelow;
  }
};

}  // namespace shearjam
