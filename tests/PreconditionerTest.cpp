// Multicolor symmetric block Gauss–Seidel / DILU against a dense host factorization; coloring;
// iteration counts against block Jacobi.
#include <gtest/gtest.h>

#include "ConjugateGradient.hpp"
#include "Preconditioner.hpp"
#include "ResistanceFixture.hpp"

using namespace shearjam;
using test::Fixture;
using test::randomColumns;

namespace {
using Block = std::array<std::array<double, 6>, 6>;

Block blockOf(const std::vector<double>& R, int n, int i, int j) {
  Block b;
  for (int q = 0; q < 6; ++q)
    for (int s = 0; s < 6; ++s) b[q][s] = R[(6 * i + q) * n + 6 * j + s];
  return b;
}
Block times(const Block& a, const Block& b) {
  Block c{};
  for (int q = 0; q < 6; ++q)
    for (int s = 0; s < 6; ++s)
      for (int u = 0; u < 6; ++u) c[q][s] += a[q][u] * b[u][s];
  return c;
}
Block inverse(const Block& a) {
  double m[6][6];
  for (int q = 0; q < 6; ++q)
    for (int s = 0; s < 6; ++s) m[q][s] = a[q][s];
  EXPECT_TRUE(invertSpd6(m));
  Block b;
  for (int q = 0; q < 6; ++q)
    for (int s = 0; s < 6; ++s) b[q][s] = m[q][s];
  return b;
}
bool nonzero(const Block& b) {
  for (const auto& row : b)
    for (double v : row)
      if (v != 0) return true;
  return false;
}
}  // namespace

TEST(Coloring, NoTwoNeighborsShareAColorAndEveryParticleHasOne) {
  Fixture f(150, 0.33);
  const int N = f.n / 6;
  const ColorClasses colors = greedyColoring(f.op.list, f.sys.x);
  auto color = Kokkos::create_mirror_view_and_copy(HostSpace(), colors.color);
  auto items = Kokkos::create_mirror_view_and_copy(HostSpace(), colors.items);
  auto offsets = Kokkos::create_mirror_view_and_copy(HostSpace(), f.op.list.offsets);
  auto nbr = Kokkos::create_mirror_view_and_copy(HostSpace(), f.op.list.neighbors);
  int maxDegree = 0;
  for (int i = 0; i < N; ++i) {
    maxDegree = std::max(maxDegree, offsets(i + 1) - offsets(i));
    for (int k = offsets(i); k < offsets(i + 1); ++k) ASSERT_NE(color(i), color(nbr(k)));
  }
  EXPECT_LE(colors.count(), maxDegree + 1);
  std::vector<int> seen(N, 0);
  for (int c = 0; c < colors.count(); ++c)
    for (int n = colors.start(c); n < colors.start(c + 1); ++n) {
      ASSERT_EQ(color(items(n)), c);
      ++seen[items(n)];
    }
  for (int i = 0; i < N; ++i) EXPECT_EQ(seen[i], 1) << "particle " << i;
}

TEST(Lubrication, CrossBlockIsTheResponseToThePartnerAndTheTransposeOfItsMirror) {
  std::mt19937_64 g(5);
  std::normal_distribution<double> n;
  for (int trial = 0; trial < 20; ++trial) {
    const double ai = trial % 2 ? 1.4 : 1.0, aj = trial % 3 ? 1.0 : 1.4;
    Vec3 d{n(g), n(g), n(g)};
    d = d * (1 / norm(d));
    const double h = 0.001 + 0.02 * trial;
    const PairResistance pij = pairResistance(ai, aj, d, h, 1.0, 0.5, 1e-3);
    const PairResistance pji = pairResistance(aj, ai, -d, h, 1.0, 0.5, 1e-3);
    double bij[6][6], bji[6][6];
    pij.crossBlock(bij);
    pji.crossBlock(bji);
    const Vec3 U{n(g), n(g), n(g)}, W{n(g), n(g), n(g)};
    Vec3 f, t;
    pij.apply(-U, Vec3{}, W, f, t);
    const double v[6] = {U.x, U.y, U.z, W.x, W.y, W.z}, ft[6] = {f.x, f.y, f.z, t.x, t.y, t.z};
    for (int q = 0; q < 6; ++q) {
      double s = 0;
      for (int u = 0; u < 6; ++u) s += bij[q][u] * v[u];
      EXPECT_NEAR(s, ft[q], 1e-12 * (1 + std::fabs(ft[q])));
      for (int u = 0; u < 6; ++u)
        EXPECT_NEAR(bij[q][u], bji[u][q], 1e-12 * (1 + std::fabs(bij[q][u])));
    }
  }
}

// M z = r with M = (D̃+L) D̃⁻¹ (D̃+Lᵀ) rebuilt densely on the host from the brute-force R:
// D̃ by the block recurrence in color order (DILU) or D̃ = D (SGS).
TEST(Preconditioner, MulticolorSweepsInvertTheDenseFactorization) {
  Fixture f(60, 0.33);
  const auto R = f.dense();
  const int n = f.n, N = n / 6;
  const PreconditionerKind kinds[2] = {PreconditionerKind::SymmetricGaussSeidel,
                                       PreconditionerKind::Dilu};
  for (const PreconditionerKind kind : kinds) {
    Preconditioner M(kind);
    ASSERT_EQ(M.update(f.op, f.sys.x), 0);
    EXPECT_EQ(M.fallbacks(), 0);
    const ColorClasses colors = greedyColoring(f.op.list, f.sys.x);
    ASSERT_EQ(M.colors(), colors.count());
    auto color = Kokkos::create_mirror_view_and_copy(HostSpace(), colors.color);
    auto items = Kokkos::create_mirror_view_and_copy(HostSpace(), colors.items);
    std::vector<Block> Dt(N), Dinv(N);
    for (int m = 0; m < N; ++m) {
      const int i = items(m);  // color order
      Dt[i] = blockOf(R, n, i, i);
      for (int j = 0; j < N && kind == PreconditionerKind::Dilu; ++j) {
        const Block Rij = blockOf(R, n, i, j);
        if (color(j) >= color(i) || !nonzero(Rij)) continue;
        const Block s = times(times(Rij, Dinv[j]), blockOf(R, n, j, i));
        for (int q = 0; q < 6; ++q)
          for (int u = 0; u < 6; ++u) Dt[i][q][u] -= s[q][u];
      }
      Dinv[i] = inverse(Dt[i]);
    }
    const View2<double> r = randomColumns(n, 2, 17), z("z", n, 2);
    M.apply(r, z);
    auto hr = Kokkos::create_mirror_view_and_copy(HostSpace(), r);
    auto hz = Kokkos::create_mirror_view_and_copy(HostSpace(), z);
    for (int c = 0; c < 2; ++c) {
      // w = (D̃ + U) z, v = D̃⁻¹ w, Mz = (D̃ + L) v; U and L by color.
      std::vector<double> w(n, 0), v(n, 0);
      auto mult = [&](const Block& b, const double* x, double* y) {
        for (int q = 0; q < 6; ++q)
          for (int u = 0; u < 6; ++u) y[q] += b[q][u] * x[u];
      };
      for (int i = 0; i < N; ++i) {
        double zi[6], out[6] = {};
        for (int q = 0; q < 6; ++q) zi[q] = hz(6 * i + q, c);
        mult(Dt[i], zi, out);
        for (int j = 0; j < N; ++j) {
          if (color(j) <= color(i)) continue;
          double zj[6];
          for (int q = 0; q < 6; ++q) zj[q] = hz(6 * j + q, c);
          mult(blockOf(R, n, i, j), zj, out);
        }
        for (int q = 0; q < 6; ++q) w[6 * i + q] = out[q];
      }
      for (int i = 0; i < N; ++i) mult(Dinv[i], &w[6 * i], &v[6 * i]);
      for (int i = 0; i < N; ++i) {
        double out[6] = {};
        mult(Dt[i], &v[6 * i], out);
        for (int j = 0; j < N; ++j)
          if (color(j) < color(i)) mult(blockOf(R, n, i, j), &v[6 * j], out);
        for (int q = 0; q < 6; ++q)
          ASSERT_NEAR(out[q], hr(6 * i + q, c), 1e-9 * (1 + std::fabs(hr(6 * i + q, c))))
              << Preconditioner::name(kind) << " row " << 6 * i + q << " column " << c;
      }
    }
  }
}

// Every preconditioner reaches the true residual; the incomplete factorization needs fewer
// iterations than block Jacobi on a suspension with near contacts (gaps down to 0.002 a).
TEST(Preconditioner, DiluNeedsFewerIterationsThanBlockJacobi) {
  Fixture f(200, 0.33);
  const View2<double> b = randomColumns(f.n, 2, 23);
  int iterations[3] = {};
  const PreconditionerKind kinds[3] = {PreconditionerKind::BlockJacobi,
                                       PreconditionerKind::SymmetricGaussSeidel,
                                       PreconditionerKind::Dilu};
  for (int m = 0; m < 3; ++m) {
    Preconditioner M(kinds[m]);
    ASSERT_EQ(M.update(f.op, f.sys.x), 0);
    const View2<double> x("x", f.n, 2);
    const CgResult res = conjugateGradient(f.op, M, b, x, 1e-10, 2000);
    ASSERT_TRUE(res.converged) << Preconditioner::name(kinds[m]);
    iterations[m] = res.iterations;
    for (int c = 0; c < 2; ++c)
      EXPECT_LT(test::relativeResidual(f.op, x, b, c), 1e-9)
          << Preconditioner::name(kinds[m]) << " column " << c;
  }
  std::printf("PCG iterations: block Jacobi %d, SGS %d, DILU %d\n", iterations[0], iterations[1],
              iterations[2]);
  EXPECT_LT(iterations[2], iterations[0]);
}
