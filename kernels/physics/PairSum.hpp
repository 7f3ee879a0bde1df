// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file PairSum.hpp
/// The generic pair driver (after LAMMPS's KOKKOS pair styles): one parallel loop over the
/// particles, each summing a pair term over its neighbor-list row. A term is a plain struct
/// with
///   static constexpr bool kTorque;   // whether it has a torque
///   KOKKOS_INLINE_FUNCTION bool onFirst(int i, int j, int k, const PairGeometry& g, double a_i,
///                                       double a_j, Vec3& force, Vec3& torque) const;
/// giving its force (and torque) on i of entry k (j = neighbors(k)), or false where it does not
/// act. The sum runs over the row in the list's order, so it is deterministic.
#include "neighbors/NeighborList.hpp"
#include "neighbors/PairGeometry.hpp"

namespace shearjam {

/// out(i, force..force+2) = Σ_k F_k, and with kTorque out(i, torque..torque+2) = Σ_k T_k.
template <class Term, class Out>
void sumOverPairs(const char* label, const Term& term, const View1<double>& radius,
                  const NeighborList& list, const PairGeometries& geom, const Out& out,
                  int forceColumn, int torqueColumn = -1) {
  static_assert(Kokkos::SpaceAccessibility<ExecSpace, typename Out::memory_space>::accessible,
                "the sums are written where the loop runs");
  auto offsets = list.offsets;
  auto nbr = list.neighbors;
  Kokkos::parallel_for(
      label, RangePolicy(0, static_cast<int>(radius.extent(0))), KOKKOS_LAMBDA(const int i) {
        Vec3 force, torque;
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const int j = nbr(k);
          Vec3 f, t;
          if (!term.onFirst(i, j, k, geom(k), radius(i), radius(j), f, t)) continue;
          force += f;
          if (Term::kTorque) torque += t;
        }
        out(i, forceColumn) = force.x, out(i, forceColumn + 1) = force.y,
               out(i, forceColumn + 2) = force.z;
        if (Term::kTorque)
          out(i, torqueColumn) = torque.x, out(i, torqueColumn + 1) = torque.y,
                 out(i, torqueColumn + 2) = torque.z;
      });
}

}  // namespace shearjam
