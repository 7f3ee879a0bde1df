// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file PairSum.hpp
/// The generic pair driver (after LAMMPS's KOKKOS pair styles, forces and virial in one pass):
/// one parallel loop over the particles, each summing a pair term over its neighbor-list row
/// into the right-hand side of the velocity solve, and the term's virial over the whole loop.
/// A term is a plain struct with
///   static constexpr const char* kName;  // its stress part's name in every output
///   static constexpr bool kTorque;   // whether it has a torque
///   KOKKOS_INLINE_FUNCTION bool onFirst(int i, int j, int k, const PairGeometry& g, double a_i,
///                                       double a_j, Vec3& force, Vec3& torque) const;
/// giving its force (and torque) on i of entry k (j = neighbors(k)), or false where it does not
/// act. The sum runs over the row in the list's order, so it is deterministic.
#include "core/ColumnSums.hpp"
#include "neighbors/NeighborList.hpp"
#include "neighbors/PairGeometry.hpp"

namespace shearjam {

namespace detail {
/// Row i of addPairTerm: its sums into b, its virial into `virial` (Sym3's component order).
template <class Term>
struct PairTermRow {
  Term term;
  View1<double> radius;
  NeighborList list;
  PairGeometries geom;
  View2<double> b;
  int col;
  bool set;

  KOKKOS_INLINE_FUNCTION void operator()(const int i, double* virial) const {
    Vec3 force, torque;
    for (int k = list.offsets(i); k < list.offsets(i + 1); ++k) {
      const int j = list.neighbors(k);
      const PairGeometry& g = geom(k);
      Vec3 f, t;
      if (!term.onFirst(i, j, k, g, radius(i), radius(j), f, t)) continue;
      force += f;
      if (Term::kTorque) torque += t;
      // −sym(r_ij ⊗ F_ij) at ½: the row of j meets the pair again.
      addTo(virial, symOuter(g.rij, f) * -0.5);
    }
    const double f3[3] = {force.x, force.y, force.z}, t3[3] = {torque.x, torque.y, torque.z};
    for (int q = 0; q < 3; ++q) {
      b(6 * i + q, col) = (set ? 0.0 : b(6 * i + q, col)) + f3[q];
      if (set || Term::kTorque)
        b(6 * i + 3 + q, col) = (set ? 0.0 : b(6 * i + 3 + q, col)) + (Term::kTorque ? t3[q] : 0);
    }
  }
};
}  // namespace detail

/// Adds the term's force (and with kTorque its torque) on each particle i to b(6i..6i+2, col)
/// (b(6i+3..6i+5, col)), or, where `set`, writes it there (torque rows 0 without kTorque), and
/// returns its virial Σ_pairs −sym(r_ij ⊗ F_ij), F_ij the force on i of the pair (torque
/// couples add only an antisymmetric part, which the stress drops).
template <class Term>
Sym3 addPairTerm(const char* label, const Term& term, const View1<double>& radius,
                 const NeighborList& list, const PairGeometries& geom, const View2<double>& b,
                 int col, bool set) {
  double sums[6] = {};
  reduceColumns(label, static_cast<int>(radius.extent(0)),
                detail::PairTermRow<Term>{term, radius, list, geom, b, col, set},
                HostSums(sums, 6));
  return {sums[0], sums[1], sums[2], sums[3], sums[4], sums[5]};
}

}  // namespace shearjam
