// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ImposedRate.hpp
/// shear.control = "rate": the velocities at the imposed rate, from one right-hand side
/// b = R_FE:E∞ + F_R + F_C (docs/model.md §Velocities); ImposedStress is the other control.
#include "sim/VelocitySolve.hpp"

namespace shearjam {

struct ImposedRate {
  /// Solves for W at `rate`; returns the stress sums of W and sets the CG iterations and the
  /// relative residual.
  static StressParts solve(VelocitySolve& v, double rate, const View2<double>& W, int& iterations,
                           double& residual) {
    v.affineForcing(rate, 0);
    const PairVirials pairs = v.pairForces(0, false);
    v.guess(W);
    iterations = v.solve(W, ColumnScalars{}, false, residual);
    return v.stress(W, 0, rate, &pairs);
  }
};

}  // namespace shearjam
