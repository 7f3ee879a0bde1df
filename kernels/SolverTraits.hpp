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
  /// Multicolor sweeps: one parallel region with barriers between colors (host threads), or
  /// one launch per color (GPUs, where a team is one block and a launch is cheap).
  static constexpr bool sweepInOneRegion =
      Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Space::memory_space>::accessible;
};

}  // namespace shearjam
