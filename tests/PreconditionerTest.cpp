// SPDX-License-Identifier: BSD-3-Clause
// Multicolor symmetric block Gauss–Seidel / DILU against a dense host factorization; coloring;
// iteration counts against block Jacobi.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "ResistanceFixture.hpp"
#include "solver/ConjugateGradient.hpp"
#include "solver/Preconditioner.hpp"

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
/// Whether two Views hold the same values, bit for bit.
template <class A, class B>
bool bitwiseEqual(const A& a, const B& b) {
  const auto ha = Kokkos::create_mirror_view_and_copy(HostSpace(), a);
  const auto hb = Kokkos::create_mirror_view_and_copy(HostSpace(), b);
  for (size_t k = 0; k < ha.size() && k < hb.size(); ++k)
    if (ha.data()[k] != hb.data()[k]) return false;
  return ha.size() == hb.size();
}
bool nonzero(const Block& b) {
  for (const auto& row : b)
    for (double v : row)
      if (v != 0) return true;
  return false;
}
}  // namespace

namespace {
/// Checks that `order` is a permutation with consistent positions, that no two particles of
/// one color class are neighbors, and that domain interiors do not touch (unless pipelined).
/// Returns the number of colored classes.
int checkOrder(const SweepOrder& order, const NeighborList& list, int N) {
  auto items = Kokkos::create_mirror_view_and_copy(HostSpace(), order.items);
  auto position = Kokkos::create_mirror_view_and_copy(HostSpace(), order.position);
  auto offsets = Kokkos::create_mirror_view_and_copy(HostSpace(), list.offsets);
  auto nbr = Kokkos::create_mirror_view_and_copy(HostSpace(), list.neighbors);
  EXPECT_EQ(order.start(0), 0);
  EXPECT_EQ(order.start(order.count()), N);
  std::vector<int> seen(N, 0), classOf(N, -1);
  for (int c = 0; c < order.count(); ++c)
    for (int n = order.start(c); n < order.start(c + 1); ++n) {
      EXPECT_EQ(position(items(n)), n);
      ++seen[items(n)];
      classOf[items(n)] = c;
    }
  for (int i = 0; i < N; ++i) EXPECT_EQ(seen[i], 1) << "particle " << i;
  for (int i = 0; i < N; ++i)
    for (int k = offsets(i); k < offsets(i + 1); ++k) {
      const int ci = classOf[i], cj = classOf[nbr(k)];
      if (ci >= order.domains) {
        EXPECT_NE(ci, cj) << "neighbors " << i << ", " << nbr(k);
      }
      // Two different interiors never touch (pipelined domains do: they have no interface).
      if (ci < order.domains && cj < order.domains && !order.pipelined) {
        EXPECT_EQ(ci, cj);
      }
    }
  return order.count() - order.domains;
}
}  // namespace

TEST(SweepOrder, ColoringPutsNoTwoNeighborsInOneColor) {
  Fixture f(150, 0.33);
  const int N = f.n / 6;
  const SweepOrder colors = greedyColoring(f.op.list, N);
  EXPECT_EQ(colors.domains, 0);
  auto offsets = Kokkos::create_mirror_view_and_copy(HostSpace(), f.op.list.offsets);
  int maxDegree = 0;
  for (int i = 0; i < N; ++i) maxDegree = std::max(maxDegree, offsets(i + 1) - offsets(i));
  const int colored = checkOrder(colors, f.op.list, N);
  EXPECT_GE(colored, 2);
  EXPECT_LE(colored, maxDegree + 1);
}

TEST(SweepOrder, DomainInteriorsPrecedeAColoredInterface) {
  Fixture f(150, 0.33);
  const int N = f.n / 6;
  const SweepOrder one = domainOrdering(f.op.list, N, 1);
  EXPECT_EQ(one.domains, 1);
  EXPECT_EQ(checkOrder(one, f.op.list, N), 0);  // one domain: no interface
  const SweepOrder three = domainOrdering(f.op.list, N, 3);
  EXPECT_EQ(three.domains, 3);
  EXPECT_GE(checkOrder(three, f.op.list, N), 1);
  const int interior = three.start(3);
  std::printf("3 domains of %d particles: %d interior\n", N, interior);
  EXPECT_GT(interior, 0);
}

// A pipelined order: every particle once, the domains all the classes (no interface), and the
// ranks the positions sorted by ((k + ½)/size(d), d), checked here pair by pair.
TEST(SweepOrder, PipelinedRanksInterleaveTheDomainsByProgress) {
  Fixture f(150, 0.33);
  const int N = f.n / 6;
  const SweepOrder order = pipelinedOrdering(f.op.list, N, 3);
  EXPECT_TRUE(order.pipelined);
  EXPECT_EQ(order.domains, 3);
  EXPECT_EQ(order.count(), 3);
  EXPECT_EQ(checkOrder(order, f.op.list, N), 0);
  auto rank = Kokkos::create_mirror_view_and_copy(HostSpace(), order.rank);
  std::vector<int> seen(N, 0), domainOf(N);
  for (int d = 0; d < 3; ++d) {
    EXPECT_GT(order.start(d + 1) - order.start(d), N / 6) << "domain " << d;
    for (int n = order.start(d); n < order.start(d + 1); ++n) domainOf[n] = d;
  }
  for (int n = 0; n < N; ++n) ++seen[rank(n)];
  for (int r = 0; r < N; ++r) ASSERT_EQ(seen[r], 1) << "rank " << r;
  const auto when = [&](int n) {  // (k + ½)/size(d)
    const int d = domainOf[n];
    return (n - order.start(d) + 0.5) / (order.start(d + 1) - order.start(d));
  };
  for (int m = 0; m < N; ++m)
    for (int n = 0; n < N; ++n) {
      if (m == n) continue;
      const bool earlier = when(m) < when(n) - 1e-12 ||
                           (std::fabs(when(m) - when(n)) <= 1e-12 && domainOf[m] < domainOf[n]);
      ASSERT_EQ(rank(m) < rank(n), earlier) << "positions " << m << ", " << n;
    }
  // One domain: the breadth-first order, ranks = positions.
  const SweepOrder one = pipelinedOrdering(f.op.list, N, 1);
  auto rank1 = Kokkos::create_mirror_view_and_copy(HostSpace(), one.rank);
  for (int n = 0; n < N; ++n) ASSERT_EQ(rank1(n), n);
}

TEST(Lubrication, CrossBlockAndApplyPartnerAreTheResponseToThePartner) {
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
    pij.coupling().crossBlock(bij);
    pji.coupling().crossBlock(bji);
    const Vec3 U{n(g), n(g), n(g)}, W{n(g), n(g), n(g)};
    Vec3 f, t, fp, tp;
    pij.apply(-U, Vec3{}, W, f, t);
    pij.coupling().applyPartner(U, W, fp, tp);
    const double v[6] = {U.x, U.y, U.z, W.x, W.y, W.z}, ft[6] = {f.x, f.y, f.z, t.x, t.y, t.z};
    const double partner[6] = {fp.x, fp.y, fp.z, tp.x, tp.y, tp.z};
    for (int q = 0; q < 6; ++q) {
      double s = 0;
      for (int u = 0; u < 6; ++u) s += bij[q][u] * v[u];
      EXPECT_NEAR(s, ft[q], 1e-12 * (1 + std::fabs(ft[q])));
      EXPECT_NEAR(partner[q], ft[q], 1e-12 * (1 + std::fabs(ft[q])));
      for (int u = 0; u < 6; ++u)
        EXPECT_NEAR(bij[q][u], bji[u][q], 1e-12 * (1 + std::fabs(bij[q][u])));
    }
  }
}

// M z = r with M = (D̃+L) D̃⁻¹ (D̃+Lᵀ) rebuilt densely on the host from the brute-force R:
// D̃ by the block recurrence in color order (DILU) or D̃ = D (SGS).
TEST(Preconditioner, SweepsInvertTheDenseFactorizationInEveryOrder) {
  Fixture f(60, 0.33);
  const auto R = f.dense();
  const int n = f.n, N = n / 6;
  struct Case {
    PreconditionerKind kind;
    int domains;  // 0: colors
    bool pipelined;
  };
  // Pipelined: 2 domains run on a team of 2 threads where there are 2, else in rank order.
  const Case cases[7] = {{PreconditionerKind::SymmetricGaussSeidel, 0, false},
                         {PreconditionerKind::Dilu, 0, false},
                         {PreconditionerKind::SymmetricGaussSeidel, 3, false},
                         {PreconditionerKind::Dilu, 1, false},
                         {PreconditionerKind::Dilu, 3, false},
                         {PreconditionerKind::SymmetricGaussSeidel, 2, true},
                         {PreconditionerKind::Dilu, 2, true}};
  for (const Case& cs : cases) {
    const PreconditionerKind kind = cs.kind;
    Preconditioner M(kind);
    M.setDomains(cs.domains);
    M.setPipelined(cs.pipelined);
    ASSERT_EQ(M.update(f.op), 0);
    EXPECT_EQ(M.fallbacks(), 0);
    EXPECT_EQ(M.pipelined(), cs.pipelined);
    const SweepOrder order = cs.pipelined     ? pipelinedOrdering(f.op.list, N, cs.domains)
                             : cs.domains > 0 ? domainOrdering(f.op.list, N, cs.domains)
                                              : greedyColoring(f.op.list, N);
    ASSERT_EQ(M.classes(), order.count());
    ASSERT_EQ(M.domains(), cs.domains);
    auto position = Kokkos::create_mirror_view_and_copy(HostSpace(), order.position);
    auto rank = Kokkos::create_mirror_view_and_copy(HostSpace(), order.rank);
    // L: the blocks R_ij with j before i in the sweep order (by rank); U = Lᵀ.
    auto before = [&](int j, int i) { return rank(position(j)) < rank(position(i)); };
    std::vector<int> byRank(N);
    auto items = Kokkos::create_mirror_view_and_copy(HostSpace(), order.items);
    for (int m = 0; m < N; ++m) byRank[rank(m)] = items(m);
    std::vector<Block> Dt(N), Dinv(N);
    for (int m = 0; m < N; ++m) {
      const int i = byRank[m];  // sweep order
      Dt[i] = blockOf(R, n, i, i);
      for (int j = 0; j < N && kind == PreconditionerKind::Dilu; ++j) {
        const Block Rij = blockOf(R, n, i, j);
        if (!before(j, i) || !nonzero(Rij)) continue;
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
      // w = (D̃ + U) z, v = D̃⁻¹ w, Mz = (D̃ + L) v.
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
          if (!before(i, j)) continue;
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
          if (before(j, i)) mult(blockOf(R, n, i, j), &v[6 * j], out);
        for (int q = 0; q < 6; ++q)
          ASSERT_NEAR(out[q], hr(6 * i + q, c), 1e-9 * (1 + std::fabs(hr(6 * i + q, c))))
              << Preconditioner::name(kind) << " domains " << cs.domains
              << (cs.pipelined ? " pipelined" : "") << " row " << 6 * i + q << " column " << c;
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
    ASSERT_EQ(M.update(f.op), 0);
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

// Eisenstat's trick is PCG with the same M on the split system: it must reach the true
// residual (checked independently of the solver) in the iterations of textbook PCG (the same
// iterates in exact arithmetic; the stop tests differ, by a few iterations at most), in every
// sweep order, leave a zero right-hand side's column at zero, and stop at once when warm-started
// from a converged solution. Column by column (in turn, or one thread each) it must do the same.
TEST(Preconditioner, EisenstatSplitMatchesPlainPcg) {
  Fixture f(200, 0.33);
  const View2<double> b = randomColumns(f.n, 3, 29);
  Kokkos::deep_copy(Kokkos::subview(b, Kokkos::ALL(), 2), 0.0);
  struct Case {
    PreconditionerKind kind;
    int domains;
    ColumnSolve columns;
    bool pipelined;
  };
  // Team: a pipelined domain per thread (one thread: one domain, in the calling thread).
  const Case cases[9] = {{PreconditionerKind::SymmetricGaussSeidel, 0, ColumnSolve::Fused, false},
                         {PreconditionerKind::Dilu, 0, ColumnSolve::Fused, false},
                         {PreconditionerKind::Dilu, 1, ColumnSolve::Fused, false},
                         {PreconditionerKind::Dilu, 3, ColumnSolve::Fused, false},
                         {PreconditionerKind::Dilu, 3, ColumnSolve::Sequential, false},
                         {PreconditionerKind::Dilu, 1, ColumnSolve::Threads, false},
                         {PreconditionerKind::Dilu, 2, ColumnSolve::Fused, true},
                         {PreconditionerKind::Dilu, 3, ColumnSolve::Sequential, true},
                         {PreconditionerKind::Dilu, 0, ColumnSolve::Team, true}};
  const char* columnNames[4] = {"", " sequential", " threads", " team"};
  const double tolerance = 1e-10;
  for (const Case& cs : cases) {
    const std::string label = std::string(Preconditioner::name(cs.kind)) + " domains " +
                              std::to_string(cs.domains) + (cs.pipelined ? " pipelined" : "") +
                              columnNames[static_cast<int>(cs.columns)];
    Preconditioner M(cs.kind);
    M.setDomains(cs.domains);
    M.setPipelined(cs.pipelined);
    M.setColumnSolve(cs.columns);
    ASSERT_EQ(M.columnSolve(), cs.columns);
    M.setSplit(true);
    ASSERT_TRUE(M.split());
    ASSERT_EQ(M.update(f.op), 0);
    const View2<double> plainX("plain", f.n, 3), x("x", f.n, 3);
    const CgResult plain = conjugateGradient(f.op, M, b, plainX, tolerance, 2000);
    CgWorkspace work;
    const CgResult split = M.solve(f.op, b, x, tolerance, 2000, work);
    ASSERT_TRUE(plain.converged) << label;
    ASSERT_TRUE(split.converged) << label;
    EXPECT_NEAR(split.iterations, plain.iterations, 3) << label;
    double worst = 0;
    for (int c = 0; c < 2; ++c) {
      const double rel = test::relativeResidual(f.op, x, b, c);
      EXPECT_LT(rel, tolerance) << label << " column " << c;
      worst = std::max(worst, rel);
    }
    EXPECT_NEAR(split.residual, worst, 1e-6 * worst) << label;  // the reported one is the true one
    auto hx = Kokkos::create_mirror_view_and_copy(HostSpace(), x);
    for (int k = 0; k < f.n; ++k) ASSERT_EQ(hx(k, 2), 0.0) << label << " row " << k;
    const CgResult again = M.solve(f.op, b, x, tolerance, 2000, work);
    EXPECT_TRUE(again.converged) << label;
    EXPECT_EQ(again.iterations, 0) << label;
    // Capped at 5 iterations from x = 0: not converged, and x is the 5th iterate (its true
    // residual below the initial 1 and above the tolerance).
    const View2<double> capped("capped", f.n, 3);
    const CgResult five = M.solve(f.op, b, capped, tolerance, 5, work);
    EXPECT_FALSE(five.converged) << label;
    EXPECT_EQ(five.iterations, 5) << label;
    const double rel = test::relativeResidual(f.op, capped, b, 0);
    EXPECT_LT(rel, 0.5) << label;
    EXPECT_GT(rel, tolerance) << label;
    std::printf("%s: plain PCG %d iterations, Eisenstat %d\n", label.c_str(), plain.iterations,
                split.iterations);
  }
}

// A column's residual unit (solve's scale) replaces |b_c| in its stopping test, in every path:
// column 0 given 10³ |b_0| stops at |r_0| ≤ tol · 10³ |b_0| in fewer iterations than alone at
// tol |b_0|; column 1 (unit 0) keeps its relative test.
TEST(Preconditioner, ResidualUnitsSetEachColumnsStoppingTest) {
  Fixture f(200, 0.33);
  const View2<double> b = randomColumns(f.n, 2, 37);
  auto hb = Kokkos::create_mirror_view_and_copy(HostSpace(), b);
  double b0 = 0;
  for (int k = 0; k < f.n; ++k) b0 += hb(k, 0) * hb(k, 0);
  b0 = std::sqrt(b0);
  const double tolerance = 1e-10, looser = 1e3;
  ColumnScalars unit;
  unit.v[0] = looser * b0;
  struct Case {
    bool split;
    ColumnSolve columns;
    const char* label;
  };
  const Case cases[4] = {{false, ColumnSolve::Fused, "plain PCG"},
                         {true, ColumnSolve::Fused, "fused"},
                         {true, ColumnSolve::Sequential, "sequential"},
                         {true, ColumnSolve::Threads, "threads"}};
  for (const Case& cs : cases) {
    Preconditioner M(PreconditionerKind::Dilu);
    M.setColumnSolve(cs.columns);
    M.setSplit(cs.split);
    ASSERT_EQ(M.update(f.op), 0);
    CgWorkspace work;
    const View2<double> x("x", f.n, 2), alone("alone", f.n, 1), scaled("scaled", f.n, 1);
    const CgResult both = M.solve(f.op, b, x, tolerance, 2000, work, unit);
    ASSERT_TRUE(both.converged) << cs.label;
    const double rel0 = test::relativeResidual(f.op, x, b, 0);
    EXPECT_LT(rel0, tolerance * looser) << cs.label;
    EXPECT_LT(test::relativeResidual(f.op, x, b, 1), tolerance) << cs.label;
    // Column 0 alone: its own norm, then the unit (the reported residual is |r|/unit)
    const View2<double> b0only = columnOf(b, 0);
    const CgResult strict = M.solve(f.op, b0only, alone, tolerance, 2000, work);
    const CgResult loose = M.solve(f.op, b0only, scaled, tolerance, 2000, work, unit);
    ASSERT_TRUE(strict.converged && loose.converged) << cs.label;
    EXPECT_LE(loose.iterations + 5, strict.iterations) << cs.label << ": 3 decades less";
    const double relLoose = test::relativeResidual(f.op, scaled, b0only, 0);
    EXPECT_LT(relLoose, tolerance * looser) << cs.label;
    EXPECT_GT(relLoose, tolerance) << cs.label << ": stopped before the relative test";
    EXPECT_NEAR(loose.residual, relLoose / looser, 1e-6 * relLoose / looser) << cs.label;
    std::printf("%s: column 0 at tol |b| %d iterations, at 10^3 tol |b| %d\n", cs.label,
                strict.iterations, loose.iterations);
  }
}

// One right-hand side per thread runs the iterations of the launched solve, column by column:
// the same iterations and, up to the order of the parallel sums, the same x.
TEST(Preconditioner, EisenstatThreadPerColumnEqualsLaunchedSolve) {
  Fixture f(300, 0.33);
  const View2<double> b = randomColumns(f.n, 2, 31);
  Preconditioner launched(PreconditionerKind::Dilu), byColumns(PreconditionerKind::Dilu);
  launched.setDomains(1);
  byColumns.setColumnSolve(ColumnSolve::Threads);
  ASSERT_EQ(launched.update(f.op), 0);
  ASSERT_EQ(byColumns.update(f.op), 0);
  ASSERT_EQ(byColumns.domains(), 1);
  const double tolerance = 1e-10;
  CgWorkspace wl, wc;
  const View2<double> x("x", f.n, 2);
  const CgResult both = byColumns.solve(f.op, b, x, tolerance, 2000, wc);
  ASSERT_TRUE(both.converged);
  auto hx = Kokkos::create_mirror_view_and_copy(HostSpace(), x);
  for (int c = 0; c < 2; ++c) {  // each column alone, launched
    const View2<double> bc = columnOf(b, c), xl("xl", f.n, 1);
    const CgResult one = launched.solve(f.op, bc, xl, tolerance, 2000, wl);
    ASSERT_TRUE(one.converged);
    EXPECT_GE(both.iterations, one.iterations);
    EXPECT_LT(test::relativeResidual(f.op, x, b, c), tolerance) << "column " << c;
    auto hl = Kokkos::create_mirror_view_and_copy(HostSpace(), xl);
    double diff = 0, norm = 0;
    for (int k = 0; k < f.n; ++k)
      diff = std::max(diff, std::abs(hx(k, c) - hl(k, 0))),
      norm = std::max(norm, std::abs(hl(k, 0)));
    EXPECT_LT(diff, 1e-12 * norm) << "column " << c;
    std::printf("column %d: %d iterations alone, max |x - x_launched| / max |x| = %.2e\n", c,
                one.iterations, diff / norm);
    const View2<double> x1("x1", f.n, 1);  // one column by threads: in the calling thread
    const CgResult single = byColumns.solve(f.op, bc, x1, tolerance, 2000, wc);
    EXPECT_EQ(single.iterations, one.iterations) << "column " << c;
    auto h1 = Kokkos::create_mirror_view_and_copy(HostSpace(), x1);
    for (int k = 0; k < f.n; ++k) ASSERT_NEAR(h1(k, 0), hl(k, 0), 1e-12 * norm) << "column " << c;
  }
}

// Pipelined sweeps, run by a team of threads (one per domain, where there are that many), give
// the sequential sweeps in rank order bit for bit: the factorization and both sweeps, against
// the same kernels called in rank order here. Several domain counts, each twice (the threads'
// timing differs from run to run).
TEST(Preconditioner, PipelinedSweepsAreTheSequentialSweepsInRankOrder) {
  Fixture f(300, 0.33);
  const int N = f.n / 6;
  for (const int domains : {2, 3}) {
    SymmetricGaussSeidel S;
    S.split = true, S.domains = domains, S.pipelined = true;
    ASSERT_EQ(S.update(f.op), 0);
    ASSERT_TRUE(S.order.pipelined);
    SymmetricGaussSeidel byRank = S;  // the same order and sides; its own factorization below
    byRank.inverse = BlockMatrices("inverse", N), byRank.pivot = BlockMatrices("pivot", N);
    byRank.shift = BlockMatrices("shift", N);
    auto rank = Kokkos::create_mirror_view_and_copy(HostSpace(), S.order.rank);
    std::vector<int> positions(N);
    for (int n = 0; n < N; ++n) positions[rank(n)] = n;
    const auto inRankOrder = [&](bool ascending, const auto& visit) {
      for (int r = 0; r < N; ++r) visit(positions[ascending ? r : N - 1 - r]);
    };
    const View1<int> counts("counts", 2);
    const SymmetricGaussSeidel::FactorRow factor{
        S.order.items, S.lower, S.diag, byRank.inverse, counts, true, byRank.pivot, byRank.shift};
    inRankOrder(true, factor);
    EXPECT_TRUE(bitwiseEqual(S.inverse, byRank.inverse)) << domains << " domains: D̃⁻¹";
    EXPECT_TRUE(bitwiseEqual(S.pivot, byRank.pivot)) << domains << " domains: D̃";
    const View2<double> r = randomColumns(f.n, 2, 43);
    for (int run = 0; run < 2; ++run) {
      const View2<double> z("z", f.n, 2), zRank("zRank", f.n, 2);
      S.forEachClass(true, "forward", S.sweepRow(r, z, true));
      inRankOrder(true, S.sweepRow(r, zRank, true));
      EXPECT_TRUE(bitwiseEqual(z, zRank)) << domains << " domains: forward sweep, run " << run;
      SymmetricGaussSeidel::SweepRow back = S.sweepRow(View2<double>(), z, false);
      back.keep = true;
      S.forEachClass(false, "backward", back);
      back.out = zRank;
      inRankOrder(false, back);
      EXPECT_TRUE(bitwiseEqual(z, zRank)) << domains << " domains: backward sweep, run " << run;
    }
    std::printf("%d pipelined domains (%s)\n", domains,
                S.pipeline.concurrent() ? "a thread each" : "in rank order");
  }
}

// The pipeline's waits cannot hang and hold whatever the threads' timing: with one domain's
// thread stalled (a sleep every 8 rows, each way), a sweep still ends, visits every row once,
// and visits each row after all of its partners that come before it in the sweep's rank order.
// (Why it cannot hang: kernels/host/SweepPipeline.hpp, "Forward progress".)
TEST(SweepPipeline, StalledThreadsNeitherHangNorBreakTheRankOrder) {
  Fixture f(300, 0.33);
  const int N = f.n / 6;
  const SweepOrder order = pipelinedOrdering(f.op.list, N, 2);
  const SweepPipeline pipeline(order, f.op.list);
  const auto items = Kokkos::create_mirror_view_and_copy(HostSpace(), order.items);
  const auto position = Kokkos::create_mirror_view_and_copy(HostSpace(), order.position);
  const auto rank = Kokkos::create_mirror_view_and_copy(HostSpace(), order.rank);
  const auto offsets = Kokkos::create_mirror_view_and_copy(HostSpace(), f.op.list.offsets);
  const auto nbr = Kokkos::create_mirror_view_and_copy(HostSpace(), f.op.list.neighbors);
  for (const int stalled : {0, 1})
    for (const bool ascending : {true, false}) {
      std::atomic<int> clock{0};
      std::vector<std::atomic<int>> visitedAt(N);
      for (auto& v : visitedAt) v = -1;
      pipeline.sweep(ascending, "stalled sweep", [&](int n) {
        const bool inStalled = n >= pipeline.first(stalled) && n < pipeline.first(stalled + 1);
        if (inStalled && n % 8 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
        EXPECT_EQ(visitedAt[n].exchange(clock++), -1) << "row " << n << " visited twice";
      });
      int late = 0;
      for (int n = 0; n < N; ++n) {
        ASSERT_GE(visitedAt[n].load(), 0) << "row " << n << " never visited";
        const int i = items(n);
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const int m = position(nbr(k));
          const bool before = ascending ? rank(m) < rank(n) : rank(m) > rank(n);
          if (before && visitedAt[m].load() > visitedAt[n].load()) ++late;
        }
      }
      EXPECT_EQ(late, 0) << "rows visited before a partner that precedes them, stalled domain "
                         << stalled << (ascending ? " forward" : " backward");
      std::printf("stalled domain %d, %s: %s\n", stalled, ascending ? "forward" : "backward",
                  pipeline.concurrent() ? "a thread each" : "in rank order");
    }
}

// Every thread on each column (Team, pipelined domains, one launch) runs the iterations of
// the launched solve over the same order: the same sweeps, the sums added in another order.
TEST(Preconditioner, TeamSolveEqualsLaunchedSolveOverItsOrder) {
  Fixture f(300, 0.33);
  const View2<double> b = randomColumns(f.n, 2, 47);
  Preconditioner team(PreconditionerKind::Dilu), launched(PreconditionerKind::Dilu);
  team.setColumnSolve(ColumnSolve::Team);
  launched.setDomains(Kokkos::DefaultHostExecutionSpace().concurrency());
  launched.setPipelined(true);
  launched.setColumnSolve(ColumnSolve::Sequential);
  ASSERT_EQ(team.update(f.op), 0);
  ASSERT_EQ(launched.update(f.op), 0);
  ASSERT_EQ(team.domains(), launched.domains());
  const double tolerance = 1e-10;
  CgWorkspace wt, wl;
  const View2<double> xt("xt", f.n, 2), xl("xl", f.n, 2);
  const CgResult byTeam = team.solve(f.op, b, xt, tolerance, 2000, wt);
  const CgResult byLaunches = launched.solve(f.op, b, xl, tolerance, 2000, wl);
  ASSERT_TRUE(byTeam.converged);
  ASSERT_TRUE(byLaunches.converged);
  EXPECT_EQ(byTeam.iterations, byLaunches.iterations);
  auto ht = Kokkos::create_mirror_view_and_copy(HostSpace(), xt);
  auto hl = Kokkos::create_mirror_view_and_copy(HostSpace(), xl);
  for (int c = 0; c < 2; ++c) {
    EXPECT_LT(test::relativeResidual(f.op, xt, b, c), tolerance) << "column " << c;
    double diff = 0, norm = 0;
    for (int k = 0; k < f.n; ++k)
      diff = std::max(diff, std::abs(ht(k, c) - hl(k, c))),
      norm = std::max(norm, std::abs(hl(k, c)));
    EXPECT_LT(diff, 1e-10 * norm) << "column " << c;
  }
  std::printf("team of %d: %d iterations, launched %d\n", team.domains(), byTeam.iterations,
              byLaunches.iterations);
}

// An update that keeps the pivots (the midpoint corrector's): D̃ stays bit for bit, L and
// D − 2D̃ come from the new operator, and the split PCG converges to the new system's true
// residual (with a stale shift it would solve another system and never pass its check).
// A factorization handed over (a checkpoint's) is kept by the next update without refactoring
// only if its order has the same layout and list; otherwise, or with refactor, it is recomputed.
TEST(Preconditioner, HandedFactorizationIsKeptOnlyForItsOrder) {
  Fixture f(200, 0.33);
  Preconditioner fresh(PreconditionerKind::Dilu);
  fresh.setDomains(1);
  ASSERT_EQ(fresh.update(f.op), 0);
  const auto copy = [](const BlockMatrices& m) {
    BlockMatrices c("copy", m.extent(0));
    Kokkos::deep_copy(c, m);
    return c;
  };
  const BlockMatrices inverse = copy(fresh.keptInverse()), pivots = copy(fresh.keptPivots());
  struct Case {
    int domains;  ///< of the handed order
    bool refactor;
    bool kept;
    bool otherList;  ///< handed with another list (one rebuilt since: the same entries here)
  };
  NeighborList rebuilt = f.op.list;
  rebuilt.neighbors = View1<int>("rebuilt", f.op.list.neighbors.extent(0));
  Kokkos::deep_copy(rebuilt.neighbors, f.op.list.neighbors);
  for (const Case cs : {Case{1, false, true, false}, Case{2, false, false, false},
                        Case{1, true, false, false}, Case{1, false, false, true}}) {
    Preconditioner M(PreconditionerKind::Dilu);
    M.setDomains(1);
    M.keepFactorization(inverse, pivots, cs.domains, cs.otherList ? rebuilt : f.op.list);
    ASSERT_EQ(M.update(f.op, cs.refactor), 0);
    EXPECT_EQ(M.keptPivots().data() == pivots.data(), cs.kept) << cs.domains << cs.refactor;
    EXPECT_EQ(M.keptInverse().data() == inverse.data(), cs.kept) << cs.domains << cs.refactor;
    EXPECT_TRUE(bitwiseEqual(M.keptPivots(), pivots)) << "the factorization of the same operator";
    // And it solves: the true residual meets the tolerance.
    const View2<double> b = randomColumns(f.n, 1, 41), x("x", f.n, 1);
    CgWorkspace work;
    ASSERT_TRUE(M.solve(f.op, b, x, 1e-10, 2000, work).converged);
    EXPECT_LT(test::relativeResidual(f.op, x, b, 0), 1e-10);
    // Handed over once: the next update with refactor false keeps its own factorization.
    ASSERT_EQ(M.update(f.op, false), 0);
    EXPECT_EQ(M.keptPivots().data() == pivots.data(), cs.kept);
  }
}

TEST(Preconditioner, KeptPivotsSolveTheNewSystem) {
  Fixture f(200, 0.33);
  ResistanceOperator moved = f.op;  // same list, other coefficients (δ 1e-3 → 2e-3)
  moved.pairs = PairResistances("moved", f.op.list.pairs);
  moved.update(f.geom, 0.5, 2e-3);
  SymmetricGaussSeidel S;
  S.split = true;
  S.domains = 1;
  ASSERT_EQ(S.update(f.op), 0);
  auto pivot = Kokkos::create_mirror_view_and_copy(HostSpace(), S.pivot);
  ASSERT_EQ(S.update(moved, false), 0);
  auto kept = Kokkos::create_mirror_view_and_copy(HostSpace(), S.pivot);
  auto shift = Kokkos::create_mirror_view_and_copy(HostSpace(), S.shift);
  BlockMatrices diag("diag", f.n / 6);
  moved.diagonalBlocks(diag);
  auto d = Kokkos::create_mirror_view_and_copy(HostSpace(), diag);
  auto items = Kokkos::create_mirror_view_and_copy(HostSpace(), S.order.items);
  for (int n = 0; n < f.n / 6; ++n)
    for (int q = 0; q < 6; ++q)
      for (int u = 0; u < 6; ++u) {
        ASSERT_EQ(kept(n, q, u), pivot(n, q, u));
        ASSERT_NEAR(shift(n, q, u), d(items(n), q, u) - 2 * kept(n, q, u),
                    1e-12 * std::abs(d(items(n), q, u)));
      }
  const View2<double> b = randomColumns(f.n, 1, 37), x("x", f.n, 1), fresh("fresh", f.n, 1);
  CgWorkspace work;
  const double tolerance = 1e-10;
  const CgResult keptSolve = eisenstatConjugateGradient(moved, S, b, x, tolerance, 2000, work);
  ASSERT_TRUE(keptSolve.converged);
  EXPECT_LT(test::relativeResidual(moved, x, b, 0), tolerance);
  ASSERT_EQ(S.update(moved), 0);  // refactored: the reference iteration count
  const CgResult freshSolve = eisenstatConjugateGradient(moved, S, b, fresh, tolerance, 2000, work);
  ASSERT_TRUE(freshSolve.converged);
  EXPECT_LE(keptSolve.iterations, 2 * freshSolve.iterations);
  std::printf("kept pivots %d iterations, refactored %d\n", keptSolve.iterations,
              freshSolve.iterations);
}
