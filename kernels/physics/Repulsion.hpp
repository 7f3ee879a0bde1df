// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Repulsion.hpp
/// The screened electrostatic repulsion as a pair term (docs/model.md §Screened repulsion), along
/// r̂_ij = (r_i − r_j)/|r_ij|, pushing i away from j:
///   |F_R| = F0 e^{-h/λ} (h > 0), F0 (h ≤ 0), optionally × c a_i a_j/(a_i + a_j): c = 2 is the
///   Derjaguin radius a_ij/a, c = 1 LF_DEM's reduced radius (F0/2 between two spheres of radius
///   a); cut off with the lubrication range.
#include "KokkosCompat.hpp"
#include "neighbors/PairGeometry.hpp"

namespace shearjam {

struct Repulsion {
  double F0 = 0;              ///< amplitude
  double debyeLength = 0.01;  ///< λ
  double radiusFactor = 0;    ///< c: 0 = plain F0; c > 0: F0 × c a_i a_j/(a_i + a_j)
  double xiMax = 0.5;         ///< range: 2h/(a_i+a_j) < ξ_max

  /// |F_R| of a pair of radii a_i, a_j at gap h.
  KOKKOS_INLINE_FUNCTION double magnitude(double ai, double aj, double h) const {
    if (F0 == 0 || 2 * h / (ai + aj) >= xiMax) return 0;
    const double amp = radiusFactor > 0 ? F0 * radiusFactor * ai * aj / (ai + aj) : F0;
    return h > 0 ? amp * math::exp(-h / debyeLength) : amp;
  }

  /// The pair term (kernels/physics/PairSum.hpp): the force on i of entry k; no torque.
  static constexpr const char* kName = "repulsion";
  static constexpr bool kTorque = false;
  KOKKOS_INLINE_FUNCTION bool onFirst(int, int, int, const PairGeometry& g, double ai, double aj,
                                      Vec3& force, Vec3&) const {
    force = magnitude(ai, aj, g.h) * (-g.d);
    return true;
  }
};

}  // namespace shearjam
