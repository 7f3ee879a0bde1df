// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file GeneralizedVector.hpp
/// Generalized velocity/force vectors: 6N-long columns of a View2, per particle
/// (U_x, U_y, U_z, Ω_x, Ω_y, Ω_z) or (F, T); one column per right-hand side. With the few
/// operations on them that the step needs.
#include "core/Spaces.hpp"
#include "core/Vec3.hpp"

namespace shearjam {

KOKKOS_INLINE_FUNCTION Vec3 load3(const View2<double>& v, int row, int col) {
  return {v(row, col), v(row + 1, col), v(row + 2, col)};
}
KOKKOS_INLINE_FUNCTION void store3(const View2<double>& v, int row, int col, const Vec3& a) {
  v(row, col) = a.x, v(row + 1, col) = a.y, v(row + 2, col) = a.z;
}

/// The largest |U| (translation) over the particles of column 0.
inline double largestSpeed(const View2<double>& W) {
  double m = 0;
  Kokkos::parallel_reduce(
      "Simulation::maxVelocity", RangePolicy(0, static_cast<int>(W.extent(0)) / 6),
      KOKKOS_LAMBDA(const int i, double& v) { v = math::max(v, norm(load3(W, 6 * i, 0))); },
      Kokkos::Max<double>(m));
  return m;
}

/// d = a − b
inline void subtract(const View2<double>& a, const View2<double>& b, const View2<double>& d) {
  Kokkos::parallel_for(
      "Simulation::subtract", RangePolicy(0, static_cast<int>(d.extent(0))),
      KOKKOS_LAMBDA(const int k) { d(k, 0) = a(k, 0) - b(k, 0); });
}

/// m = (a + b)/2
inline void average(const View2<double>& a, const View2<double>& b, const View2<double>& m) {
  Kokkos::parallel_for(
      "GeneralizedVector::average", RangePolicy(0, static_cast<int>(m.extent(0))),
      KOKKOS_LAMBDA(const int k) { m(k, 0) = 0.5 * (a(k, 0) + b(k, 0)); });
}

/// D += W_translation dt: the non-affine displacement of the step.
inline void accumulateDisplacement(const View2<double>& W, double dt, const View2<double>& D) {
  Kokkos::parallel_for(
      "Simulation::displacement", RangePolicy(0, static_cast<int>(D.extent(0))),
      KOKKOS_LAMBDA(const int i) {
        for (int q = 0; q < 3; ++q) D(i, q) += W(6 * i + q, 0) * dt;
      });
}

/// The largest entry of a (0 when empty or all negative).
inline double largestRadius(const View1<double>& a) {
  double m = 0;
  Kokkos::parallel_reduce(
      "Simulation::maxRadius", RangePolicy(0, static_cast<int>(a.extent(0))),
      KOKKOS_LAMBDA(const int i, double& v) { v = math::max(v, a(i)); }, Kokkos::Max<double>(m));
  return m;
}
}  // namespace shearjam
