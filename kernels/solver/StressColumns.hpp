// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file StressColumns.hpp
/// Stress control's two right-hand sides (docs/model.md §Velocities): column A, the unit-rate
/// forcing, and column B, the forces at rest. Their Gram sums, the residual units that share
/// solver.tolerance between them, and their combination into the velocities.
#include <algorithm>
#include <cmath>

#include "core/ColumnSums.hpp"

namespace shearjam {

/// |b_A|², b_A·b_B and |b_B|² of the stress-control columns b = (b_A, b_B).
struct ColumnGram {
  double aa = 0, ab = 0, bb = 0;

  /// |γ̇ b_A + b_B|: the right-hand side of the velocities γ̇ U_A + U_B.
  double combined(double rate) const {
    return std::sqrt(std::max(0.0, rate * rate * aa + 2 * rate * ab + bb));
  }
};

/// row(k, sums): the terms of ColumnGram at row k.
struct ColumnGramRows {
  View2<double> b;
  KOKKOS_INLINE_FUNCTION void operator()(const int k, double* sums) const {
    const double a = b(k, 0), c = b(k, 1);
    sums[0] += a * a, sums[1] += a * c, sums[2] += c * c;
  }
};

inline ColumnGram columnGram(const View2<double>& b, const HostSums& sums) {
  reduceColumns("Simulation::columnGram", static_cast<int>(b.extent(0)), ColumnGramRows{b}, sums);
  return {sums(0), sums(1), sums(2)};
}

/// The residual units of the stress-control columns (Preconditioner::solve's scale). The
/// second column is solved as W₀ = γ̇₀ U_A + U_B (right-hand side γ̇₀ b_A + b_B) around a base
/// rate γ̇₀, so the velocities are W = W₀ + (γ̇ − γ̇₀) U_A, and solver.tolerance bounds their
/// residual: |r_W₀| + |γ̇ − γ̇₀| |r_A| ≤ tol |γ̇ b_A + b_B| when W₀ has the share `share` of
/// it and A the rest, at the expected rate γ̇ ≈ `rate`, with |γ̇ − γ̇₀| ≤ `change`. Around the
/// last rate, the change is small and column A stops early; γ̇₀ = 0 with change |γ̇| is the
/// plain split (A, B). Where γ̇₀ b_A + b_B = 0 (no contact or repulsive forces at γ̇₀ = 0),
/// W₀ = 0 and A takes all of it.
/// Zeros (each column its own |b_c|) where the change is 0 or not finite.
inline ColumnScalars columnUnits(const ColumnGram& g, double rate, double base, double change,
                                 double share) {
  ColumnScalars unit;
  const double b = g.combined(rate);
  if (!(change > 0) || !std::isfinite(change) || !(b > 0)) return unit;
  const double shareW = g.combined(base) > 0 ? share : 0.0;
  unit.v[0] = (1 - shareW) * b / change;
  unit.v[1] = shareW * b;  // 0 with γ̇₀ b_A + b_B = 0: x = 0
  return unit;
}

/// U(:,1) += base · U(:,0): the second column from U_B to W₀ = γ̇₀ U_A + U_B and back (−γ̇₀).
inline void shiftColumn(const View2<double>& U, double base) {
  Kokkos::parallel_for(
      "Simulation::shiftColumn", RangePolicy(0, static_cast<int>(U.extent(0))),
      KOKKOS_LAMBDA(const int k) { U(k, 1) += base * U(k, 0); });
}

/// W(:,0) = rate · U(:,0) + U(:,1): the stress-controlled velocities (docs/model.md §Velocities).
inline void combineColumns(const View2<double>& U, double rate, const View2<double>& W) {
  Kokkos::parallel_for(
      "Simulation::combine", RangePolicy(0, static_cast<int>(W.extent(0))),
      KOKKOS_LAMBDA(const int k) { W(k, 0) = rate * U(k, 0) + U(k, 1); });
}

}  // namespace shearjam
