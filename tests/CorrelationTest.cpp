// SPDX-License-Identifier: BSD-3-Clause
// The non-affine velocity correlation: pair sums under the Lees–Edwards minimum image, and the
// exponential fit, on exact data and on a synthetic random field of known correlation length.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "observables/VelocityCorrelation.hpp"
#include "sim/Correlation.hpp"

using namespace shearjam;

TEST(Correlation, FitRecoversAnExactExponential) {
  const double width = 0.25, xi = 2.3, alpha = 0.7;
  std::vector<double> sums(40), counts(40);
  for (int b = 8; b < 40; ++b) {  // no pairs closer than 2a
    counts[b] = 100 + 7 * b;
    sums[b] = counts[b] * alpha * std::exp(-(b + 0.5) * width / xi);
  }
  const CorrelationFit f = fitExponential(sums, counts, width);
  EXPECT_EQ(f.points, 32);
  EXPECT_NEAR(f.xi, xi, 1e-10);
  EXPECT_NEAR(f.alpha, alpha, 1e-10);
  EXPECT_NEAR(f.rMin, 8.5 * width, 1e-12);
  EXPECT_LT(f.xiErr, 1e-8) << "no scatter, no error";
  // The fit stops where c turns negative (noise beyond the correlation length).
  sums[20] = -1;
  EXPECT_EQ(fitExponential(sums, counts, width).points, 12);
}

TEST(Correlation, SyntheticFieldOfKnownLengthReturnsThatLength) {
  // Gaussian velocities with covariance <v_i·v_j> = 3 exp(−r_ij/ξ) (r: Lees–Edwards minimum
  // image in a sheared box), drawn through a Cholesky factor, many realizations.
  const int N = 400, realizations = 40;
  const double xi = 1.2, width = 0.25;
  Box box{16, 16, 16, 0};
  box.shear(0.37);  // an offset: distances across y must use the shifted image
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  std::vector<Vec3> r(N);
  for (auto& p : r) p = Vec3{u(rng) * box.Lx, u(rng) * box.Ly, u(rng) * box.Lz};
  std::vector<double> L(static_cast<size_t>(N) * N, 0.0);  // lower Cholesky factor
  for (int i = 0; i < N; ++i)
    for (int j = 0; j <= i; ++j) {
      double s = std::exp(-norm(box.separation(r[i], r[j])) / xi);
      for (int k = 0; k < j; ++k) s -= L[i * N + k] * L[j * N + k];
      L[i * N + j] = i == j ? std::sqrt(s + 1e-9) : s / L[j * N + j];
      ASSERT_TRUE(std::isfinite(L[i * N + j])) << "covariance not positive definite";
    }
  Positions x("x", N);
  auto hx = Kokkos::create_mirror_view(x);
  for (int i = 0; i < N; ++i) hx(i, 0) = r[i].x, hx(i, 1) = r[i].y, hx(i, 2) = r[i].z;
  Kokkos::deep_copy(x, hx);
  const int bins = 32;  // to r = 8 = L/2
  View1<double> sums("sums", bins), counts("counts", bins);
  View2<double> v("v", N, 3);
  auto hv = Kokkos::create_mirror_view(v);
  for (int m = 0; m < realizations; ++m) {
    for (int q = 0; q < 3; ++q) {
      std::vector<double> z(N);
      for (double& e : z) e = g(rng);
      for (int i = 0; i < N; ++i) {
        double s = 0;
        for (int k = 0; k <= i; ++k) s += L[i * N + k] * z[k];
        hv(i, q) = s;
      }
    }
    Kokkos::deep_copy(v, hv);
    addVelocityCorrelation(box, x, v, width, sums, counts);
  }
  auto hs = Kokkos::create_mirror_view_and_copy(HostSpace(), sums);
  auto hc = Kokkos::create_mirror_view_and_copy(HostSpace(), counts);
  // Counts: every pair within r < 8 once per realization (independent brute force).
  double pairs = 0;
  for (int i = 0; i < N; ++i)
    for (int j = i + 1; j < N; ++j) pairs += norm(box.separation(r[i], r[j])) < bins * width;
  double total = 0;
  for (int b = 0; b < bins; ++b) total += hc(b);
  EXPECT_EQ(total, pairs * realizations);
  std::vector<double> s(hs.data(), hs.data() + bins), c(hc.data(), hc.data() + bins);
  const CorrelationFit f = fitExponential(s, c, width);
  EXPECT_GE(f.points, 8);
  EXPECT_NEAR(f.xi, xi, 0.1 * xi) << "alpha " << f.alpha << ", " << f.points << " points";
  EXPECT_NEAR(f.alpha, 3.0, 0.45) << "<v·v> at r = 0 is 3 (three unit-variance components)";
}
