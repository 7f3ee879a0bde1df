// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file PairForces.hpp
/// Rate-independent pair forces on each particle: the screened repulsion along
/// r̂_ij = (r_i − r_j)/|r_ij| (pushing i away from j) and the frictional contact (Contacts.hpp).
///   repulsion: |F_R| = F0 e^{-h/λ} (h > 0), F0 (h ≤ 0), optionally × c a_i a_j/(a_i + a_j):
///              c = 2 is the Derjaguin radius a_ij/a, c = 1 LF_DEM's reduced radius (F0/2 between
///              two spheres of radius a); cut off with the lubrication range (docs/model.md
///              §Screened repulsion)
#include "physics/Contacts.hpp"

namespace shearjam {

struct PairForceModel {
  double F0 = 0;              ///< repulsion amplitude
  double debyeLength = 0.01;  ///< λ
  double radiusFactor = 0;    ///< c: 0 = plain F0; c > 0: F0 × c a_i a_j/(a_i + a_j)
  double xiMax = 0.5;         ///< repulsion range: 2h/(a_i+a_j) < ξ_max
  ContactLaw contact;         ///< springs and friction

  KOKKOS_INLINE_FUNCTION double repulsion(double ai, double aj, double h) const {
    if (F0 == 0 || 2 * h / (ai + aj) >= xiMax) return 0;
    const double amp = radiusFactor > 0 ? F0 * radiusFactor * ai * aj / (ai + aj) : F0;
    return h > 0 ? amp * math::exp(-h / debyeLength) : amp;
  }
};

/// Per particle: repulsion force (columns 0..2), contact force (3..5), contact torque (6..8).
using PartForces = Kokkos::View<double* [9], MemSpace>;

inline void computePairForces(const PairForceModel& model, const View1<double>& radius,
                              const NeighborList& list, const PairGeometries& geom,
                              const ContactHistory& history, const PartForces& forces) {
  const int N = static_cast<int>(radius.extent(0));
  auto offsets = list.offsets;
  auto nbr = list.neighbors;
  Kokkos::parallel_for(
      "PairForces::compute", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
        Vec3 fr, fc, tc;
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const int j = nbr(k);
          const PairGeometry& g = geom(k);
          fr += model.repulsion(radius(i), radius(j), g.h) * (-g.d);
          if (g.h >= 0) continue;
          double side;
          const ContactState& s = history.of(i, j, k, side);
          Vec3 f, t;
          model.contact.onFirst(g, radius(i), radius(j), s, side, f, t);
          fc += f;
          tc += t;
        }
        const Vec3 parts[3] = {fr, fc, tc};
        for (int p = 0; p < 3; ++p)
          forces(i, 3 * p) = parts[p].x, forces(i, 3 * p + 1) = parts[p].y,
                        forces(i, 3 * p + 2) = parts[p].z;
      });
}

/// b(:,col) = (F_R + F_C, T_C), plus b(:,col) itself if `add`.
inline void setPairForces(const PartForces& f, const View2<double>& b, int col, bool add) {
  Kokkos::parallel_for(
      "Simulation::pairForcesRhs", RangePolicy(0, static_cast<int>(f.extent(0))),
      KOKKOS_LAMBDA(const int i) {
        for (int q = 0; q < 3; ++q) {
          b(6 * i + q, col) = (add ? b(6 * i + q, col) : 0.0) + f(i, q) + f(i, 3 + q);
          b(6 * i + 3 + q, col) = (add ? b(6 * i + 3 + q, col) : 0.0) + f(i, 6 + q);
        }
      });
}

}  // namespace shearjam
