// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file StepInfo.hpp
/// What a velocity evaluation and a step measure: the stress by part, the rate, the solve.
#include "observables/Stress.hpp"

namespace shearjam {

/// Stress by part (StressPart, named by kStressPartNames) in units of the run's stress unit (σ0,
/// or η0γ̇ for F0 = 0), particle parts only.
struct StressReport {
  Sym3 part[kStressParts];
  Sym3 total() const {
    Sym3 t = part[0];
    for (int p = 1; p < kStressParts; ++p) t += part[p];
    return t;
  }
};

struct StepInfo {
  double dt = 0;
  double rate = 0;  ///< γ̇ of the step (internal units; rate()/rateUnit() in the run's)
  double rateIndependentStress = 0;  ///< stress control: σ_B,xy of F_R + F_C alone [run's unit]
  int cgIterations = 0;
  double cgResidual = 0;
  double maxOverlap = 0;  ///< largest overlap [a] (negative: smallest gap)
  StressReport stress;    ///< instantaneous, at the velocity evaluation used for the step
};

}  // namespace shearjam
