// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file GeneralizedVector.hpp
/// Generalized velocity/force vectors: 6N-long columns of a View2, per particle
/// (U_x, U_y, U_z, Ω_x, Ω_y, Ω_z) or (F, T); one column per right-hand side.
#include "core/Spaces.hpp"
#include "core/Vec3.hpp"

namespace shearjam {

KOKKOS_INLINE_FUNCTION Vec3 load3(const View2<double>& v, int row, int col) {
  return {v(row, col), v(row + 1, col), v(row + 2, col)};
}
KOKKOS_INLINE_FUNCTION void store3(const View2<double>& v, int row, int col, const Vec3& a) {
  v(row, col) = a.x, v(row + 1, col) = a.y, v(row + 2, col) = a.z;
}

}  // namespace shearjam
