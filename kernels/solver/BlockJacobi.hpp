// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file BlockJacobi.hpp
/// Block-Jacobi preconditioner: each particle's 6×6 diagonal block, inverted once per step by a
/// small Cholesky factorization (the blocks are symmetric positive definite).
#include "physics/ResistanceOperator.hpp"

namespace shearjam {

/// Inverts a symmetric positive definite 6×6 matrix in place (Cholesky, then L^-T L^-1).
/// Returns false if it is not positive definite.
// Hand-written: KokkosBatched's SerialLU+InverseLU (3.4: no Cholesky) is 1.1-1.5x slower (NOTES).
KOKKOS_INLINE_FUNCTION bool invertSpd6(double m[6][6]) {
  double L[6][6] = {};
  for (int j = 0; j < 6; ++j) {
    double s = m[j][j];
    for (int k = 0; k < j; ++k) s -= L[j][k] * L[j][k];
    if (!(s > 0)) return false;
    L[j][j] = math::sqrt(s);
    for (int i = j + 1; i < 6; ++i) {
      double t = m[i][j];
      for (int k = 0; k < j; ++k) t -= L[i][k] * L[j][k];
      L[i][j] = t / L[j][j];
    }
  }
  double Li[6][6] = {};  // L^-1 (lower triangular)
  for (int i = 0; i < 6; ++i) {
    Li[i][i] = 1 / L[i][i];
    for (int j = 0; j < i; ++j) {
      double s = 0;
      for (int k = j; k < i; ++k) s -= L[i][k] * Li[k][j];
      Li[i][j] = s / L[i][i];
    }
  }
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j <= i; ++j) {
      double s = 0;
      for (int k = i; k < 6; ++k) s += Li[k][i] * Li[k][j];
      m[i][j] = m[j][i] = s;
    }
  return true;
}

struct BlockJacobi {
  BlockMatrices inverse;

  /// Builds the inverses; returns the number of blocks that were not positive definite.
  int update(const ResistanceOperator& op) {
    const int N = static_cast<int>(op.radius.extent(0));
    if (static_cast<int>(inverse.extent(0)) != N)
      inverse = BlockMatrices("BlockJacobi::inverse", N);
    op.diagonalBlocks(inverse);
    auto inv = inverse;
    int failures = 0;
    Kokkos::parallel_reduce(
        "BlockJacobi::invert", RangePolicy(0, N),
        KOKKOS_LAMBDA(const int i, int& bad) {
          double m[6][6];
          for (int q = 0; q < 6; ++q)
            for (int s = 0; s < 6; ++s) m[q][s] = inv(i, q, s);
          if (!invertSpd6(m)) {
            ++bad;
            return;
          }
          for (int q = 0; q < 6; ++q)
            for (int s = 0; s < 6; ++s) inv(i, q, s) = m[q][s];
        },
        failures);
    return failures;
  }

  /// row(i, sums): z_i = B_i^-1 r_i; adds r_i·r_i to sums[c] and r_i·z_i to sums[ncol + c].
  struct Rows {
    BlockMatrices inv;
    View2<double> r, z;
    int ncol;

    KOKKOS_INLINE_FUNCTION void operator()(const int i, double* sums) const {
      for (int c = 0; c < ncol; ++c) {
        double rr = 0, rz = 0;
        for (int q = 0; q < 6; ++q) {
          double s = 0;
          for (int t = 0; t < 6; ++t) s += inv(i, q, t) * r(6 * i + t, c);
          z(6 * i + q, c) = s;
          rr += r(6 * i + q, c) * r(6 * i + q, c), rz += r(6 * i + q, c) * s;
        }
        if (sums) sums[c] += rr, sums[ncol + c] += rz;
      }
    }
  };
  Rows rows(const View2<double>& r, const View2<double>& z) const {
    return {inverse, r, z, static_cast<int>(r.extent(1))};
  }

  /// z = M^-1 r, column by column.
  void apply(const View2<double>& r, const View2<double>& z) const {
    const auto row = rows(r, z);
    Kokkos::parallel_for(
        "BlockJacobi::apply", RangePolicy(0, static_cast<int>(inverse.extent(0))),
        KOKKOS_LAMBDA(const int i) { row(i, nullptr); });
  }

  /// z = M^-1 r and sums = (r·r, r·z) per column (2 ncol values) in the same pass.
  void applyDot(const View2<double>& r, const View2<double>& z, const HostSums& sums) const {
    reduceColumns("BlockJacobi::applyDot", static_cast<int>(inverse.extent(0)), rows(r, z), sums);
  }
};

}  // namespace shearjam
