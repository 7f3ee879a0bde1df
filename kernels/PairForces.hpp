#pragma once
/// \file PairForces.hpp
/// Rate-independent pair forces on each particle: the screened repulsion and the normal contact
/// spring, both along r̂_ij = (r_i − r_j)/|r_ij| (pushing i away from j).
///   repulsion: |F_R| = F0 e^{-h/λ} (h > 0), F0 (h ≤ 0), optionally × a_ij/a (Derjaguin),
///              cut off with the lubrication range (MODEL.md §Forces 2)
///   contact:   |F_C| = k_n δ, δ = −h > 0 (MODEL.md §Forces 3)
#include "PairGeometry.hpp"

namespace shearjam {

struct PairForceModel {
  double F0 = 0;              ///< repulsion amplitude
  double debyeLength = 0.01;  ///< λ
  bool derjaguin = false;     ///< scale F0 by a_ij = 2 a_i a_j/(a_i + a_j)
  double xiMax = 0.5;         ///< repulsion range: 2h/(a_i+a_j) < ξ_max
  double kn = 0;              ///< normal stiffness

  KOKKOS_INLINE_FUNCTION double repulsion(double ai, double aj, double h) const {
    if (F0 == 0 || 2 * h / (ai + aj) >= xiMax) return 0;
    const double amp = derjaguin ? F0 * 2 * ai * aj / (ai + aj) : F0;
    return h > 0 ? amp * math::exp(-h / debyeLength) : amp;
  }
  KOKKOS_INLINE_FUNCTION double contact(double h) const { return h < 0 ? -kn * h : 0; }
};

/// Force on i, one 3-vector per part (repulsion, contact) in columns (0..2) and (3..5).
using PartForces = Kokkos::View<double* [6], MemSpace>;

inline void computePairForces(const PairForceModel& model, const View1<double>& radius,
                              const NeighborList& list, const PairGeometries& geom,
                              const PartForces& forces) {
  const int N = static_cast<int>(radius.extent(0));
  auto offsets = list.offsets;
  auto nbr = list.neighbors;
  Kokkos::parallel_for(
      "PairForces::compute", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
        Vec3 fr, fc;
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const PairGeometry& g = geom(k);
          const Vec3 away = -g.d;  // r̂_ij
          fr += model.repulsion(radius(i), radius(nbr(k)), g.h) * away;
          fc += model.contact(g.h) * away;
        }
        forces(i, 0) = fr.x, forces(i, 1) = fr.y, forces(i, 2) = fr.z;
        forces(i, 3) = fc.x, forces(i, 4) = fc.y, forces(i, 5) = fc.z;
      });
}

}  // namespace shearjam
