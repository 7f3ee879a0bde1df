// SPDX-License-Identifier: BSD-3-Clause
#include "sim/Integrator.hpp"

#include <algorithm>

#include "core/GeneralizedVector.hpp"
#include "sim/RungeKuttaChebyshev.hpp"

namespace shearjam {
namespace {

/// integrator.method = "euler": Y₀ + dt·U₀, nothing beyond the step's start.
class Euler final : public Integrator {
 public:
  bool evaluatesStages() const override { return false; }
  SchemeResult trial(StageEvaluator& f, double, const StepInfo& first, const View2<double>& U0,
                     int&) override {
    SchemeResult r;
    r.U = &U0, r.rate = f.rate(), r.info = first;
    return r;
  }
};

/// integrator.method = "midpoint": the predictor Y₀ + dt/2·U₀, the corrector's U½ there, and
/// Y₀ + dt·U½ (its stress is the step's).
class Midpoint final : public Integrator {
 public:
  SchemeResult trial(StageEvaluator& f, double dt, const StepInfo&, const View2<double>& U0,
                     int& iterations) override {
    SchemeResult r;
    r.info = f.evaluate(U0, f.rate(), 0.5 * dt, 1.0);  // at t + dt/2
    iterations += r.info.cgIterations;
    r.U = &f.velocities(), r.rate = f.rate();
    return r;
  }
};

/// integrator.method = "heun": LF_DEM's predictor–corrector (System::timeStepMovePredictor,
/// timeStepMoveCorrector). The predictor Y₀ + dt·U₀, the corrector's U₁ there, and
/// Y₀ + dt·(U₀ + U₁)/2, the rate averaged alike; its stress is the two evaluations' mean.
class Heun final : public Integrator {
 public:
  explicit Heun(int rows) : mean_("Heun::mean", rows, 1) {}
  SchemeResult trial(StageEvaluator& f, double dt, const StepInfo& first, const View2<double>& U0,
                     int& iterations) override {
    const double rate0 = f.rate();
    // U₀ kept first: without error control it is the live velocities, which the corrector's
    // solve overwrites (the mean was U₁ alone, a scheme stable only to half Heun's step).
    Kokkos::deep_copy(mean_, U0);
    SchemeResult r;
    r.info = f.evaluate(U0, rate0, dt, 1.0);  // at t + dt
    iterations += r.info.cgIterations;
    average(mean_, f.velocities(), mean_);
    r.U = &mean_, r.rate = 0.5 * (rate0 + f.rate());
    StressReport& s = r.info.stress;
    const auto mean = [](Sym3& part, const Sym3& atStart) {
      part += atStart;
      part = part * 0.5;
    };
    for (int p = 0; p < kStressParts; ++p) mean(s.part[p], first.stress.part[p]);
    r.info.maxOverlap = std::max(r.info.maxOverlap, first.maxOverlap);
    return r;
  }

 private:
  View2<double> mean_;
};

}  // namespace

std::unique_ptr<Integrator> makeIntegrator(const Params::Integrator& p, int rows) {
  switch (p.method) {
    case choice::Method::Rkc:
      return std::make_unique<RungeKuttaChebyshev>(static_cast<int>(p.stages), rows);
    case choice::Method::Midpoint:
      return std::make_unique<Midpoint>();
    case choice::Method::Heun:
      return std::make_unique<Heun>(rows);
    case choice::Method::Euler:
      break;
  }
  return std::make_unique<Euler>();
}

}  // namespace shearjam
