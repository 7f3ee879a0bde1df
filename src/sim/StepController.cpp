// SPDX-License-Identifier: BSD-3-Clause
#include "sim/StepController.hpp"

#include <algorithm>
#include <cmath>

namespace shearjam {

StepController::Verdict StepController::judge(double error, double dt, bool byFiniteCone) {
  const double factor = error > 0 ? kSafety * std::sqrt(tolerance_ / error) : kGrowth;
  Verdict v;
  if (error <= tolerance_) {
    v.accepted = true;
    nextStep_ = dt * std::min(factor, kGrowth);
    return v;
  }
  const bool firstOrder =
      model_ == choice::ErrorModel::Stiff || (model_ == choice::ErrorModel::Cones && byFiniteCone);
  v.redoFactor = std::max(firstOrder ? kSafety * tolerance_ / error : factor, kShrink);
  return v;
}

}  // namespace shearjam
