// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Chebyshev.hpp
/// The stages of the second-order Runge–Kutta–Chebyshev method (Sommeijer, Shampine & Verwer
/// 1997), for integrator.method = "rkc". Its stability interval grows as ~0.65 s² with the
/// stage count s, so a step whose length is held by stiff, real, negative modes (the contact
/// springs of a sticking network) can be ~s²/4 times the explicit midpoint's for s times its
/// solves. Stage j is Y_j = (1 − μ_j − ν_j) Y_0 + μ_j Y_{j−1} + ν_j Y_{j−2}
///                        + μ̃_j h F(Y_{j−1}) + γ̃_j h F(Y_0),  with Y_1 = Y_0 + μ̃_1 h F(Y_0),
/// and the step's result is Y_s.
#include <vector>

namespace shearjam {

struct ChebyshevStage {
  double mu = 0, nu = 0, muTilde = 0, gammaTilde = 0;
  double c = 0;  ///< the stage's time as a fraction of the step (Y_j ≈ y(t + c_j h))
};

/// Damping ε of the stability polynomial: |R(z)| ≤ 1 − ε/3 roughly inside the interval.
inline constexpr double kChebyshevDamping = 2.0 / 13.0;

/// Stages 1..s (index 0 holds Y_0: c = 0); s ≥ 2.
std::vector<ChebyshevStage> chebyshevStages(int s, double damping = kChebyshevDamping);

/// β(s): the method is stable for real λh in [−β, 0].
double chebyshevStabilityBound(int s, double damping = kChebyshevDamping);

}  // namespace shearjam
