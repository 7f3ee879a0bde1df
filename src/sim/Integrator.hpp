// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Integrator.hpp
/// The time-stepping schemes (integrator.method) behind one interface. A scheme sees the
/// engine only as a StageEvaluator: velocity evaluations at states advanced from the step's
/// start. It returns the velocities U whose advance Y₀ + dt·U is the step; the engine owns the
/// state, the step's length and its error control.
#include <limits>
#include <memory>

#include "config/Params.hpp"
#include "core/GeneralizedVector.hpp"
#include "sim/StepInfo.hpp"

namespace shearjam {

/// The velocity evaluations of one step, every one from the step's start Y₀.
class StageEvaluator {
 public:
  /// W = F(Y₀ + dt·V) at the step's time + c·dt: positions, box and springs advanced from the
  /// start by the velocities V and the rate; returns the evaluation (stress, overlap, solve).
  virtual StepInfo evaluate(const View2<double>& V, double rate, double dt, double c) = 0;
  /// W and γ̇ of the last evaluation.
  virtual const View2<double>& velocities() const = 0;
  virtual double rate() const = 0;
  /// W back to U₀ (the next solve starts from it); the rate and the warm starts stay.
  virtual void resetVelocities() = 0;
  /// Positions, springs, velocities, rate and warm starts as at the step's start.
  virtual void backToStart() = 0;

 protected:
  ~StageEvaluator() = default;
};

/// One trial of a step: Y₀ + dt·(U, rate) is its result; `info` its stress (at dt/2) and
/// largest overlap.
struct SchemeResult {
  const View2<double>* U = nullptr;
  double rate = 0;
  StepInfo info;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  /// Whether the scheme evaluates beyond Y₀ (all but Euler): the engine then keeps the start.
  virtual bool evaluatesStages() const { return true; }
  /// Before a step's trials, U₀ = F(Y₀) solved: rkc "auto" estimates its spectral radius.
  /// Adds the solves' CG iterations to `iterations`.
  virtual void prepare(StageEvaluator&, const View2<double>& /*U0*/, long /*step*/,
                       int& /*iterations*/) {}
  /// The longest step the scheme knows to be stable (inf: none known).
  virtual double longestStableStep() const { return std::numeric_limits<double>::infinity(); }
  /// The solves (Chebyshev stages) a step dt takes; 0 for the schemes that do not count them.
  virtual int stages(double /*dt*/) const { return 0; }
  /// A trial of length dt from U₀ (`first`: its evaluation); adds the CG iterations. Without
  /// error control U₀ is the live velocities, which each evaluation overwrites: a scheme that
  /// needs U₀ after its first evaluation keeps a copy.
  virtual SchemeResult trial(StageEvaluator& f, double dt, const StepInfo& first,
                             const View2<double>& U0, int& iterations) = 0;
  /// k_n was scaled by `ratio`: the stiff modes (the springs') scale with it.
  virtual void scaleStiffness(double /*ratio*/) {}
  /// rkc "auto": the last estimate [1/internal time] (0: none yet), checkpointed.
  virtual double spectralRadius() const { return 0; }
  virtual void setSpectralRadius(double) {}
};

/// The scheme integrator.method names, for velocity vectors of `rows` rows.
std::unique_ptr<Integrator> makeIntegrator(const Params::Integrator& p, int rows);

}  // namespace shearjam
