// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file StepController.hpp
/// integrator.step = "error": accepts or redoes a trial step by its local error estimate
/// against integrator.tolerance, and proposes the next step's length (docs/model.md §Time
/// integration). The estimate is Euler's local error, O(dt²), so dt·(tol/error)^½ would meet the
/// tolerance; with error_model = "stiff" a redo assumes O(dt) instead, as a young spring's loading,
/// shorter than the step, gives, and with "cones" only when such a spring sets the error
/// (perf/NOTES.md, issue 34).
#include <limits>

#include "config/Params.hpp"

namespace shearjam {

class StepController {
 public:
  /// The next dt is dt·kSafety·(tol/error)^½, at most kGrowth·dt; a rejected step is redone at
  /// its factor, at least kShrink, kMaxRejections times at most.
  static constexpr double kSafety = 0.9, kGrowth = 2.0, kShrink = 0.2;
  static constexpr int kMaxRejections = 20;

  explicit StepController(const Params::Integrator& p)
      : tolerance_(p.tolerance), model_(p.error_model) {}

  /// A trial's verdict: accepted (and the next step proposed), or the factor to redo it with.
  struct Verdict {
    bool accepted = false;
    double redoFactor = 1;
  };
  /// `byFiniteCone`: the error's largest term is the stretch of a spring with a finite cone
  /// (error_model = "cones" then redoes at the O(dt) factor).
  Verdict judge(double error, double dt, bool byFiniteCone = false);

  /// The step the last accepted one proposes: at most this (0 before the first).
  double limit(double dt) const { return nextStep_ > 0 && nextStep_ < dt ? nextStep_ : dt; }
  /// The longest step in which a spring that starts to load at slip speed `slip` keeps the
  /// tolerance (spring_onset = "bounded"): its stretch term dt·|U_s − U_s0| is about dt·slip/2
  /// when the slip halts within the step, so dt ≤ 2·kSafety·tol/slip (perf/NOTES.md, issue 34:
  /// factors 0.9 to 4 measured, 1.8 did least work).
  double onsetStep(double slip) const {
    return slip > 0 ? onsetAllowance() / slip : std::numeric_limits<double>::infinity();
  }
  /// The same allowance past an approaching pair's predicted touch (spring_onset = "touches"):
  /// from there its springs load as a contact's at a step's start does.
  double onsetAllowance() const { return 2 * kSafety * tolerance_; }
  /// How far past a loaded spring's release a step may run, as allowance/J with J the velocity
  /// jump there (spring_release = "bounded"): the error after the jump is about (dt − t*)·J.
  /// 4·kSafety·tol: factors 1 to 8 × 0.9 measured at μ_s = ∞, 4 did least work (perf/NOTES.md,
  /// issue 34, session 33).
  double releaseAllowance() const { return 4 * kSafety * tolerance_; }
  double tolerance() const { return tolerance_; }

  /// The proposal, for checkpoints.
  double nextStep() const { return nextStep_; }
  void setNextStep(double dt) { nextStep_ = dt; }

 private:
  double tolerance_;
  choice::ErrorModel model_;
  double nextStep_ = 0;
};

}  // namespace shearjam
