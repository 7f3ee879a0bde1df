// SPDX-License-Identifier: BSD-3-Clause
// The Runge–Kutta–Chebyshev stages (sim/Chebyshev.hpp) against what the method must be: its
// stage times end at 1, its stability polynomial is second order and bounded by 1 on
// [−β(s), 0] with β(s) ≈ 0.65 s², and it converges at second order on a nonlinear equation.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "sim/Chebyshev.hpp"

using namespace shearjam;

namespace {

/// One step of y' = f(t, y) from y0 over h, by the stages' recursion.
double chebyshevStep(int s, const std::function<double(double, double)>& f, double t, double y0,
                     double h) {
  const std::vector<ChebyshevStage> st = chebyshevStages(s);
  const double f0 = f(t, y0);
  double before = y0, last = y0 + st[1].muTilde * h * f0;
  for (int j = 2; j <= s; ++j) {
    const ChebyshevStage& g = st[j];
    const double next = (1 - g.mu - g.nu) * y0 + g.mu * last + g.nu * before +
                        g.muTilde * h * f(t + st[j - 1].c * h, last) + g.gammaTilde * h * f0;
    before = last, last = next;
  }
  return last;
}

/// R(z): one step of y' = λy from 1, z = λh.
double amplification(int s, double z) {
  return chebyshevStep(
      s, [z](double, double y) { return z * y; }, 0, 1, 1);
}

}  // namespace

TEST(Chebyshev, StageTimesRiseToOne) {
  for (int s : {2, 3, 4, 6, 10, 20}) {
    const std::vector<ChebyshevStage> st = chebyshevStages(s);
    ASSERT_EQ(st.size(), static_cast<size_t>(s + 1));
    EXPECT_NEAR(st[s].c, 1.0, 1e-12) << "s = " << s;
    for (int j = 1; j <= s; ++j) EXPECT_GT(st[j].c, st[j - 1].c) << "s = " << s << ", j = " << j;
  }
}

TEST(Chebyshev, AmplificationIsSecondOrderAndBoundedOnTheStabilityInterval) {
  for (int s : {2, 3, 4, 6, 10}) {
    // R(z) − e^z = O(z³): halving z divides it by 8.
    const double e1 = amplification(s, -1e-2) - std::exp(-1e-2);
    const double e2 = amplification(s, -5e-3) - std::exp(-5e-3);
    EXPECT_NEAR(e1 / e2, 8.0, 0.1) << "s = " << s;
    const double beta = chebyshevStabilityBound(s);
    // ε = 2/13 keeps β(s) near 0.65 s² for large s; β(2) = 1.96, just below the midpoint's 2.
    EXPECT_GT(beta, 0.49 * s * s) << "s = " << s;
    if (s >= 6) {
      EXPECT_NEAR(beta / (s * s), 0.65, 0.03) << "s = " << s;
    }
    for (int k = 0; k <= 4000; ++k) {
      const double z = -beta * k / 4000.0;
      ASSERT_LE(std::fabs(amplification(s, z)), 1.0 + 1e-12) << "s = " << s << ", z = " << z;
    }
    // β is the interval the polynomial's Chebyshev part spans; |R| ≤ 1 reaches at most 18%
    // beyond it (s = 3), so the bound is tight enough to choose stages by.
    EXPECT_GT(std::fabs(amplification(s, -1.25 * beta)), 1.0) << "s = " << s;
  }
}

TEST(Chebyshev, ConvergesAtSecondOrderOnANonlinearEquation) {
  // y' = −y² + cos t, y(0) = 1, to t = 1: against a 4000-step reference of the same scheme,
  // the error falls 4× per halving of h.
  auto f = [](double t, double y) { return -y * y + std::cos(t); };
  auto integrate = [&](int s, int n) {
    double y = 1;
    for (int k = 0; k < n; ++k) y = chebyshevStep(s, f, k / double(n), y, 1.0 / n);
    return y;
  };
  for (int s : {3, 5}) {
    const double ref = integrate(s, 4000);
    const double a = std::fabs(integrate(s, 20) - ref), b = std::fabs(integrate(s, 40) - ref);
    EXPECT_NEAR(a / b, 4.0, 0.4) << "s = " << s;
    EXPECT_LT(a, 1e-3) << "s = " << s;
  }
}
