// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file RungeKuttaChebyshev.hpp
/// integrator.method = "rkc": second-order Runge–Kutta–Chebyshev steps (sim/Chebyshev.hpp), of
/// a fixed stage count or ("auto") each step's fewest for its dt and the spectral radius of the
/// velocities' Jacobian, estimated by power iteration at a step's start.
#include <vector>

#include "sim/Chebyshev.hpp"
#include "sim/Integrator.hpp"

namespace shearjam {

class RungeKuttaChebyshev final : public Integrator {
 public:
  /// `stages`: per step, or 0 for "auto".
  RungeKuttaChebyshev(int stages, int rows);

  void prepare(StageEvaluator& f, const View2<double>& U0, long step, int& iterations) override;
  double longestStableStep() const override;
  /// Fixed, or "auto": the fewest whose stability interval holds dt·ρ with the margin.
  int stages(double dt) const override;
  SchemeResult trial(StageEvaluator& f, double dt, const StepInfo& first, const View2<double>& U0,
                     int& iterations) override;
  void scaleStiffness(double ratio) override { spectralRadius_ *= ratio; }
  double spectralRadius() const override { return spectralRadius_; }
  void setSpectralRadius(double rho) override { spectralRadius_ = rho; }

  /// "auto": stages up to kMaxAutoStages; the interval holds kStabilityMargin·dt·ρ (the power
  /// iteration approaches ρ from below; RKC's codes take 1.2), re-estimated every
  /// kSpectralInterval steps; the probe moves at most kProbeDisplacement [a], far above the
  /// solve's error and far below any contact's change.
  static constexpr int kMaxAutoStages = 20, kSpectralInterval = 25, kPowerIterations = 6;
  static constexpr double kStabilityMargin = 1.2, kProbeDisplacement = 1e-6;

 private:
  /// |λ|max of the velocities' Jacobian at the step's start (U0 = F(Y₀)), by power iteration
  /// on finite differences v ← (F(Y₀ + δv) − U₀)/δ, each a solve from the step's start (RKC's
  /// own estimate, Sommeijer et al. 1997).
  void estimateSpectralRadius(StageEvaluator& f, const View2<double>& U0, int& iterations);

  int fixedStages_;  ///< 0: "auto"
  /// The stages of s = 2.. (index s; only the fixed s unless "auto") and their bounds β(s).
  std::vector<std::vector<ChebyshevStage>> stages_;
  std::vector<double> stabilityBound_;
  View2<double> stageV_[3];  ///< V_{j−2}, V_{j−1}, V_j ((Y_j − Y₀)/dt)
  /// The last estimate of the spectral radius [1/internal time] (0: none yet).
  double spectralRadius_ = 0;
  HostSums probeNorm_{"RungeKuttaChebyshev::probeNorm", 1};  ///< |v| of the power iteration
};

}  // namespace shearjam
