// SPDX-License-Identifier: BSD-3-Clause
#include "sim/Chebyshev.hpp"

#include <stdexcept>

namespace shearjam {
namespace {

/// T_j(x), T_j'(x), T_j''(x) for j = 0..s.
struct Chebyshev {
  std::vector<double> t, d1, d2;
  Chebyshev(int s, double x) : t(s + 1), d1(s + 1), d2(s + 1) {
    t[0] = 1, d1[0] = 0, d2[0] = 0;
    t[1] = x, d1[1] = 1, d2[1] = 0;
    for (int j = 2; j <= s; ++j) {
      t[j] = 2 * x * t[j - 1] - t[j - 2];
      d1[j] = 2 * t[j - 1] + 2 * x * d1[j - 1] - d1[j - 2];
      d2[j] = 4 * d1[j - 1] + 2 * x * d2[j - 1] - d2[j - 2];
    }
  }
};

}  // namespace

std::vector<ChebyshevStage> chebyshevStages(int s, double damping) {
  if (s < 2) throw std::invalid_argument("chebyshevStages: s must be at least 2");
  const double w0 = 1 + damping / (static_cast<double>(s) * s);
  const Chebyshev T(s, w0);
  const double w1 = T.d1[s] / T.d2[s];
  // b_j = T_j''/T_j'² makes every stage second order in its own time; b_0 = b_1 = b_2.
  std::vector<double> b(s + 1);
  for (int j = 2; j <= s; ++j) b[j] = T.d2[j] / (T.d1[j] * T.d1[j]);
  b[0] = b[1] = b[2];
  std::vector<ChebyshevStage> st(s + 1);
  st[1].muTilde = b[1] * w1;
  st[1].c = st[1].muTilde;
  for (int j = 2; j <= s; ++j) {
    ChebyshevStage& g = st[j];
    g.mu = 2 * b[j] * w0 / b[j - 1];
    g.nu = -b[j] / b[j - 2];
    g.muTilde = 2 * b[j] * w1 / b[j - 1];
    g.gammaTilde = -(1 - b[j - 1] * T.t[j - 1]) * g.muTilde;
    // y' = 1 through the same recursion: the stage's time.
    g.c = g.mu * st[j - 1].c + g.nu * st[j - 2].c + g.muTilde + g.gammaTilde;
  }
  return st;
}

double chebyshevStabilityBound(int s, double damping) {
  const double w0 = 1 + damping / (static_cast<double>(s) * s);
  const Chebyshev T(s, w0);
  return (1 + w0) * T.d2[s] / T.d1[s];  // w0 + w1 z = −1
}

}  // namespace shearjam
