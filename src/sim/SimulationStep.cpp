// SPDX-License-Identifier: BSD-3-Clause
// Simulation's time step: its length, the scheme's trials from the step's start, their error
// control, and the advance (the rest of the engine: Simulation.cpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "physics/ContactStepLimits.hpp"
#include "sim/Simulation.hpp"
#include "sim/StepKernels.hpp"

namespace shearjam {

void Simulation::keepStepStart() {
  if (W0_.extent(0) != W_.extent(0)) {
    W0_ = View2<double>("Simulation::W0", W_.extent(0), 1);
    dW_ = View2<double>("Simulation::dW", W_.extent(0), 1);
  }
  Kokkos::deep_copy(W0_, W_);
  if (imposedStress_.active()) imposedStress_.keepStart();
}

void Simulation::restoreStepStart(double rate, double rateChange) {
  // As if the rejected corrector had not been solved: the predictor's velocities and rate, and
  // a warm-start history that holds only them (the next solve starts from them).
  Kokkos::deep_copy(W_, W0_);
  if (imposedStress_.active()) imposedStress_.restoreStart();
  rate_ = rate;
  imposedStress_.setRateChange(rateChange);
  warmStart_.restart(time_);
}

void Simulation::advance(const View2<double>& W, double rate, double dt, bool fromStage) {
  PhaseScope timed(timing_, Phase::Advance);
  trial_.box = live_.box;
  trial_.box.shear(rate * dt);
  advancePositions(trial_.box, live_.x, W, rate, dt, trial_.x);
  const ContactStates& from = fromStage ? trial_.contacts.state : live_.contacts.state;
  if (fromStage)
    contactsOfTheStage(op_.list, live_.contacts.state, trial_.contacts.state,
                       params_.integrator.stage_contacts == choice::StageContacts::Stage);
  advanceContacts(op_.list, geom_, radius_, W, rate, dt, from, trial_.contacts.state);
}

void Simulation::takeTrial() {
  live_.box = trial_.box;
  std::swap(live_.x, trial_.x);
  std::swap(live_.contacts.state, trial_.contacts.state);
}

void Simulation::resetTrialSprings() {
  // Its callers have just dropped the old trial springs (the peak memory): always made anew.
  trial_.contacts.state = ContactStates("Simulation::trialSprings", live_.contacts.state.extent(0));
  Kokkos::deep_copy(trial_.contacts.state, live_.contacts.state);
  trial_.contacts.mirror = live_.contacts.mirror;
}

double Simulation::stepSize(const View2<double>& W, double& wMax) const {
  PhaseScope timed(timing_, Phase::Advance);
  wMax = largestSpeed(W);
  // Largest non-affine displacement, contact slip (when friction acts) and strain per step
  // ≤ disp_max (docs/model.md §Time integration); the strain also ≤ run.output_strain, so that
  // every output interval has a step of its own (error-controlled steps in a dilute flow outgrow
  // it). Under stress control γ̇ may approach zero (or turn negative) in a jammed state: the step is
  // then bounded by the rate of a suspension at the jamming viscosity (ImposedStress::jamRate).
  const double dMax = params_.integrator.disp_max;
  const double strainMax = std::min(dMax, params_.run.output_strain);
  double speed = std::max({std::fabs(rate_) * dMax / strainMax, wMax, imposedStress_.jamRate()});
  const bool lastStep = params_.integrator.slip_source == choice::SlipSource::LastStep;
  if (lastStep && lastStepSlip_ >= 0)
    speed = std::max(speed, lastStepSlip_);
  else
    speed = std::max(speed, boundedContactSlip(W, rate_, live_.contacts.state));
  return dMax / (speed > 0 ? speed : rateUnit_);
}

double Simulation::boundedContactSlip(const View2<double>& W, double rate,
                                      const ContactStates& states) const {
  // "displacement" bounds both slips whenever friction acts (slip_bound "friction", the
  // published runs' rule) or the sliding slip alone ("sliding", LF_DEM's rule); "error" those
  // of the springs that act (its error estimate holds the rest).
  const ContactLaw& c = forceModel_.contact;
  if (!c.frictional()) return 0;
  const Params::Integrator& in = params_.integrator;
  const bool both = !in.errorControlled() && in.slip_bound == choice::SlipBound::Friction;
  const bool rolling = in.errorControlled() ? c.muR > 0 : both;
  return largestContactSlip(op_.list, geom_, radius_, W, rate, states, both || c.muS > 0, rolling);
}

double Simulation::springStepBound() const {
  const ContactLaw& c = forceModel_.contact;
  const Params::Integrator& in = params_.integrator;
  double dt = std::numeric_limits<double>::infinity();
  if (!c.frictional()) return dt;
  if (in.boundsSpringOnsets())
    dt = std::min(dt, control_.onsetStep(largestOnsetSlip(op_.list, geom_, radius_, W0_, rate_,
                                                          live_.contacts.state, c)));
  if (in.boundsSpringReleases())
    dt =
        std::min(dt, longestStepPastReleases(op_.list, geom_, radius_, W0_, rate_,
                                             live_.contacts.state, c, control_.releaseAllowance()));
  // With a critical load friction starts later, at F_n = F_CL: the onsets above count it.
  if (in.boundsTouches() && c.criticalLoad == 0)
    dt = std::min(dt, longestStepPastTouches(op_.list, geom_, radius_, W0_, rate_,
                                             live_.contacts.state, c, control_.onsetAllowance()));
  return dt;
}

LocalError Simulation::localError(const View2<double>& U, double rate, double dt,
                                  double rateAtStart) {
  PhaseScope timed(timing_, Phase::Advance);
  // Euler's step x₀ + dt·U₀ against the method's x₀ + dt·U: dt·|U − U₀|, on every particle's
  // non-affine position, on the affine motion across a contact (|Δγ̇| (a_i + a_j)), and, where
  // friction acts, on the springs' stretches (the slips are linear in the velocities).
  // With error_model = "stiff" or "cones" a stretch's term is at most its cone's diameter;
  // "cones" also tells whether a spring with a finite cone set the error, measuring the finite
  // (μ < ∞) and the unbounded (μ = ∞) springs apart.
  subtract(U, W0_, dW_);
  const double dRate = rate - rateAtStart;
  LocalError e;
  e.value = dt * std::max(largestSpeed(dW_), std::fabs(dRate) * 2 * largestRadius_);
  const ContactLaw& c = forceModel_.contact;
  if (!c.frictional()) return e;
  const ContactLaw* cones = params_.integrator.conesBoundStretches() ? &c : nullptr;
  auto stretches = [&](bool sliding, bool rolling) {
    return sliding || rolling
               ? largestContactSlip(op_.list, geom_, radius_, dW_, dRate, trial_.contacts.state,
                                    sliding, rolling, dt, cones)
               : 0.0;
  };
  if (params_.integrator.error_model != choice::ErrorModel::Cones) {
    e.value = std::max(e.value, stretches(c.muS > 0, c.muR > 0));
    return e;
  }
  const bool finiteS = c.muS > 0 && std::isfinite(c.muS),
             finiteR = c.muR > 0 && std::isfinite(c.muR);
  const double finite = stretches(finiteS, finiteR);
  const double unbounded = stretches(c.muS > 0 && !finiteS, c.muR > 0 && !finiteR);
  e.byFiniteCone = finite > std::max(e.value, unbounded);
  e.value = std::max({e.value, finite, unbounded});
  return e;
}

void Simulation::diagnoseTrial(const View2<double>& U, double rate, double rate0, double dt,
                               double error, bool accepted) {
  PhaseScope timed(timing_, Phase::Advance);
  StepTrial t;  // the live state is the step's start; the trial's, its last stage
  t.list = &op_.list, t.history = &trial_.contacts, t.law = &forceModel_.contact;
  t.radius = radius_, t.start = live_.box, t.x0 = live_.x;
  t.from = live_.contacts.state, t.lastGeom = geom_;
  t.U = U, t.dU = dW_;  // localError's U − U₀
  t.rate = rate, t.rate0 = rate0, t.dt = dt, t.error = error, t.largestRadius = largestRadius_;
  t.coneBounded = params_.integrator.conesBoundStretches();
  const RedoRecord r = redoDiagnosis_.diagnose(t, !accepted);
  if (!accepted) ++redoCounts_[r.cause];
  redoDiagnosis_.log(steps_, strain_, lastStages_, control_.tolerance(), accepted, r);
}

/// The evaluations of one step, for its scheme: each a trial state built from the live one,
/// which stays the step's start.
class Simulation::StepStages final : public StageEvaluator {
 public:
  explicit StepStages(Simulation& sim)
      : sim_(sim), rate_(sim.rate_), rateChange_(sim.imposedStress_.rateChange()) {}

  StepInfo evaluate(const View2<double>& V, double rate, double dt, double c) override {
    sim_.advance(V, rate, dt);
    return sim_.solve(sim_.trial_, sim_.time_ + c * dt, false);
  }
  const View2<double>& velocities() const override { return sim_.W_; }
  double rate() const override { return sim_.rate_; }
  void resetVelocities() override { Kokkos::deep_copy(sim_.W_, sim_.W0_); }
  void backToStart() override { sim_.restoreStepStart(rate_, rateChange_); }

 private:
  Simulation& sim_;
  const double rate_, rateChange_;  ///< at the step's start
};

StepInfo Simulation::step() {
  ProfilingRegion region("Simulation::step");
  refreshNeighbors();
  // Refactor every solver.refactor_interval steps (and at a new order, SymmetricGaussSeidel)
  StepInfo info = solve(live_, time_, steps_ % params_.solver.refactor_interval == 0);
  double wMax = 0;
  double dt = stepSize(W_, wMax);
  auto requireFinite = [&](double speed) {
    if (!std::isfinite(speed) || !std::isfinite(rate_) || !std::isfinite(info.stress.total().xy))
      throw SimulationError(fmt::format(
          "strain {:.6f}, step {}: velocities, rate or stress are not finite", strain_, steps_));
  };
  requireFinite(wMax);
  // The step's velocities and rate: Euler's U₀, the midpoint's U½, or the Chebyshev stages'
  // combination (x₀ + dt·U is the step's result in each).
  const View2<double>* U = &W_;
  double stepRate = rate_;
  if (integrator_->evaluatesStages()) {
    const bool controlled = params_.integrator.errorControlled();
    const double rateAtStart = rate_, rateChangeAtStart = imposedStress_.rateChange();
    if (controlled) {
      keepStepStart();
      // Before prepare(): geom_ and the springs are still the live state's.
      dt = std::min(control_.limit(dt), springStepBound());
    }
    StepStages stages(*this);
    // U₀ as kept (error control), else the live velocities (uncontrolled midpoint).
    const View2<double>& U0 = controlled ? W0_ : W_;
    integrator_->prepare(stages, U0, steps_, info.cgIterations);
    dt = std::min(dt, integrator_->longestStableStep());
    const StepInfo first = info;
    int iterations = info.cgIterations;
    auto redo = [&](double factor) {  // from the step's start, with dt × factor
      ++rejectedSteps_;
      dt *= factor;
      restoreStepStart(rateAtStart, rateChangeAtStart);
    };
    for (int rejected = 0;; ++rejected) {
      try {
        if (const int s = integrator_->stages(dt)) lastStages_ = s;
        const SchemeResult r = integrator_->trial(stages, dt, first, U0, iterations);
        info = r.info, U = r.U, stepRate = r.rate;
      } catch (const UnusableState& e) {
        // A trial stage so far from the step's start (a long first step into a fresh packing)
        // that it overlaps beyond the abort or its system is ill-conditioned: an unusable
        // trial, like one whose error is too large. Its iterations were spent all the same.
        if (!controlled || rejected == StepController::kMaxRejections) throw;
        iterations += e.iterations;
        ++redoCounts_[RedoCause::Unusable];
        if (redoDiagnosis_.logging()) {
          RedoRecord r;
          r.cause = RedoCause::Unusable, r.dt = dt;
          redoDiagnosis_.log(steps_, strain_, lastStages_, control_.tolerance(), false, r);
        }
        redo(StepController::kShrink);
        continue;
      }
      wMax = largestSpeed(*U);
      requireFinite(wMax);
      if (!controlled) break;
      const LocalError local = localError(*U, stepRate, dt, rateAtStart);
      const double error = local.value;
      const StepController::Verdict verdict = control_.judge(error, dt, local.byFiniteCone);
      if (verdict.accepted) {
        if (redoDiagnosis_.logging()) diagnoseTrial(*U, stepRate, rateAtStart, dt, error, true);
        break;
      }
      if (rejected == StepController::kMaxRejections)
        throw SimulationError(fmt::format(
            "strain {:.6f}, step {}: the local error {:.3e} a stays above integrator.tolerance = "
            "{:g} after {} smaller steps (dt = {:.3e})",
            strain_, steps_, error, control_.tolerance(), StepController::kMaxRejections, dt));
      diagnoseTrial(*U, stepRate, rateAtStart, dt, error, false);
      redo(verdict.redoFactor);
    }
    info.cgIterations = iterations;
  }
  // slip_source "last_step": the slip of the velocities moved with, where the last stage left
  // the contacts (LF_DEM's corrector increments them at the predictor's normals).
  if (params_.integrator.slip_source == choice::SlipSource::LastStep)
    lastStepSlip_ = boundedContactSlip(
        *U, stepRate,
        integrator_->evaluatesStages() ? trial_.contacts.state : live_.contacts.state);
  advance(*U, stepRate, dt,
          integrator_->evaluatesStages() &&
              params_.integrator.stage_contacts != choice::StageContacts::Start);
  takeTrial();
  accumulateDisplacement(*U, dt, displacement_);
  info.dt = dt;
  info.rate = stepRate;
  time_ += dt;
  strain_ += stepRate * dt;
  const double kn = stiffness_.next(forceModel_.contact.kn, info.maxOverlap, strain_);
  if (kn != forceModel_.contact.kn) setStiffness(kn);
  strainSinceBuild_ += std::fabs(stepRate) * dt;
  driftSinceBuild_ += wMax * dt;
  ++steps_;
  return info;
}

}  // namespace shearjam
