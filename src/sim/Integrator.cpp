// SPDX-License-Identifier: BSD-3-Clause
#include "sim/Integrator.hpp"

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

}  // namespace

std::unique_ptr<Integrator> makeIntegrator(const Params::Integrator& p, int rows) {
  switch (p.method) {
    case choice::Method::Rkc:
      return std::make_unique<RungeKuttaChebyshev>(static_cast<int>(p.stages), rows);
    case choice::Method::Midpoint:
      return std::make_unique<Midpoint>();
    case choice::Method::Euler:
      break;
  }
  return std::make_unique<Euler>();
}

}  // namespace shearjam
