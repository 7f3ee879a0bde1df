// SPDX-License-Identifier: BSD-3-Clause
// The matrix-free resistance operator against a dense assembly; SPD; PCG with several RHS.
#include <gtest/gtest.h>

#include <random>

#include "ResistanceFixture.hpp"
#include "solver/BlockJacobi.hpp"
#include "solver/ConjugateGradient.hpp"

using namespace shearjam;
using test::Fixture;
using test::randomColumns;

TEST(ResistanceOperator, MatrixFreeApplyEqualsDenseAssembly) {
  Fixture f(80);
  const auto R = f.dense();
  const View2<double> x = randomColumns(f.n, 2, 1), y("y", f.n, 2);
  f.op.apply(x, y);
  auto hx = Kokkos::create_mirror_view_and_copy(HostSpace(), x);
  auto hy = Kokkos::create_mirror_view_and_copy(HostSpace(), y);
  for (int c = 0; c < 2; ++c)
    for (int r = 0; r < f.n; ++r) {
      double s = 0;
      for (int k = 0; k < f.n; ++k) s += R[r * f.n + k] * hx(k, c);
      ASSERT_NEAR(hy(r, c), s, 1e-10 * (1 + std::fabs(s))) << "row " << r;
    }
}

TEST(ResistanceOperator, SymmetricPositiveDefinite) {
  Fixture f(80, 0.33);
  const View2<double> x = randomColumns(f.n, 1, 2), y = randomColumns(f.n, 1, 3);
  View2<double> Rx("Rx", f.n, 1), Ry("Ry", f.n, 1);
  f.op.apply(x, Rx);
  f.op.apply(y, Ry);
  auto hx = Kokkos::create_mirror_view_and_copy(HostSpace(), x);
  auto hy = Kokkos::create_mirror_view_and_copy(HostSpace(), y);
  auto hRx = Kokkos::create_mirror_view_and_copy(HostSpace(), Rx);
  auto hRy = Kokkos::create_mirror_view_and_copy(HostSpace(), Ry);
  double xRy = 0, yRx = 0, xRx = 0;
  for (int k = 0; k < f.n; ++k)
    xRy += hx(k, 0) * hRy(k, 0), yRx += hy(k, 0) * hRx(k, 0), xRx += hx(k, 0) * hRx(k, 0);
  EXPECT_NEAR(xRy, yRx, 1e-10 * std::fabs(xRy));
  EXPECT_GT(xRx, 0);
  // Dense Cholesky succeeds: positive definite.
  auto R = f.dense();
  const int n = f.n;
  for (int j = 0; j < n; ++j) {
    double s = R[j * n + j];
    for (int k = 0; k < j; ++k) s -= R[j * n + k] * R[j * n + k];
    ASSERT_GT(s, 0) << "pivot " << j;
    const double l = std::sqrt(s);
    R[j * n + j] = l;
    for (int i = j + 1; i < n; ++i) {
      double t = R[i * n + j];
      for (int k = 0; k < j; ++k) t -= R[i * n + k] * R[j * n + k];
      R[i * n + j] = t / l;
    }
  }
}

TEST(ResistanceOperator, BlockJacobiInvertsTheDiagonal) {
  Fixture f(40);
  BlockJacobi M;
  ASSERT_EQ(M.update(f.op), 0);
  BlockMatrices blocks("blocks", f.n / 6);
  f.op.diagonalBlocks(blocks);
  auto hb = Kokkos::create_mirror_view_and_copy(HostSpace(), blocks);
  auto hi = Kokkos::create_mirror_view_and_copy(HostSpace(), M.inverse);
  for (int i = 0; i < f.n / 6; ++i)
    for (int q = 0; q < 6; ++q)
      for (int s = 0; s < 6; ++s) {
        double p = 0;
        for (int t = 0; t < 6; ++t) p += hb(i, q, t) * hi(i, t, s);
        ASSERT_NEAR(p, q == s ? 1.0 : 0.0, 1e-9);
      }
}

TEST(ConjugateGradient, SolvesSeveralRightHandSidesToTolerance) {
  Fixture f(120, 0.33);
  BlockJacobi M;
  ASSERT_EQ(M.update(f.op), 0);
  const View2<double> b = randomColumns(f.n, 2, 9), x("x", f.n, 2);
  const CgResult res = conjugateGradient(f.op, M, b, x, 1e-10, 1000);
  EXPECT_TRUE(res.converged);
  EXPECT_LE(res.residual, 1e-10);
  EXPECT_GT(res.iterations, 0);
  // Independent residual check.
  for (int c = 0; c < 2; ++c)
    EXPECT_LT(test::relativeResidual(f.op, x, b, c), 1e-9) << "column " << c;
  // A warm start from the solution converges at once.
  const CgResult again = conjugateGradient(f.op, M, b, x, 1e-8, 1000);
  EXPECT_EQ(again.iterations, 0);
}

TEST(ConjugateGradient, ReportsNonConvergence) {
  Fixture f(60, 0.33);
  BlockJacobi M;
  M.update(f.op);
  const View2<double> b = randomColumns(f.n, 1, 4), x("x", f.n, 1);
  const CgResult res = conjugateGradient(f.op, M, b, x, 1e-14, 2);
  EXPECT_FALSE(res.converged);
  EXPECT_EQ(res.iterations, 2);
  EXPECT_GT(res.residual, 1e-14);
}
