// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Simulation.hpp
/// The host loop of one run: neighbors → geometry → forces → resistance → PCG → stress → advance.
/// Internal units: lengths a (small radius), 6πη0 = 1, forces F0 (or 6πη0a²γ̇ when F0 = 0).
#include <memory>
#include <stdexcept>
#include <string>

#include "config/Params.hpp"
#include "observables/Rattlers.hpp"
#include "observables/Stress.hpp"
#include "physics/ContactRecords.hpp"
#include "sim/Configuration.hpp"
#include "sim/ImposedStress.hpp"
#include "sim/Integrator.hpp"
#include "sim/PhaseTimes.hpp"
#include "sim/RedoDiagnosis.hpp"
#include "sim/SimulationState.hpp"
#include "sim/State.hpp"
#include "sim/StepController.hpp"
#include "sim/StepInfo.hpp"
#include "sim/StiffnessAdapter.hpp"
#include "sim/WarmStart.hpp"
#include "solver/ConjugateGradient.hpp"
#include "solver/Preconditioner.hpp"

namespace shearjam {

/// A run that cannot go on (NaN, overlap beyond the limit, PCG not converging): the message is
/// the diagnostic.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A state the velocities cannot be trusted at: a solve that missed solver.tolerance in
/// solver.max_iterations, or an overlap beyond run.overlap_abort. Met in a trial stage of an
/// error-controlled step it rejects the step (a smaller dt is tried); anywhere else it ends the
/// run. `iterations`: the CG iterations the solve spent.
class UnusableState : public SimulationError {
 public:
  UnusableState(const std::string& what, int spent) : SimulationError(what), iterations(spent) {}
  int iterations;
};

/// step = "error": a trial's local error estimate [a], and whether the stretch of a spring with
/// a finite cone is its largest term.
struct LocalError {
  double value = 0;
  bool byFiniteCone = false;
};

class Simulation {
 public:
  Simulation(const Params& params, Configuration configuration);

  /// One time step (Euler, midpoint or Runge–Kutta–Chebyshev); returns what it measured.
  StepInfo step();

  /// Solves for the velocities at the current positions (no motion): fills velocities().
  StepInfo evaluate();

  /// The state between steps (host copy), for checkpoints.
  SimulationState state() const;
  /// Continues from a state taken by state() of a run with the same parameters: the following
  /// steps are bit-identical to those of that run (same thread count and backend).
  void restore(const SimulationState& s);

  double strain() const { return strain_; }
  double time() const { return time_; }
  double rate() const { return rate_; }
  long steps() const { return steps_; }
  /// integrator.step = "error": steps redone with a smaller dt (each cost a corrector solve).
  long rejectedSteps() const { return rejectedSteps_; }
  /// Velocity evaluations (solves) since the start: every step's, its redone trials' and the
  /// spectral-radius probes'.
  long evaluations() const { return evaluations_; }
  /// The redone steps by cause (RedoDiagnosis.hpp); they sum to rejectedSteps().
  const RedoCounts& redoCounts() const { return redoCounts_; }
  /// rkc: the stages of the last step, and (stages "auto") the last spectral radius estimate.
  int lastStages() const { return lastStages_; }
  double spectralRadius() const { return integrator_->spectralRadius(); }
  double kn() const { return forceModel_.contact.kn; }
  const Preconditioner& preconditioner() const { return precond_; }
  /// Accumulate per-phase wall times into `times` (null: off, the default; fences when on).
  void timePhases(PhaseTimes* times) { timing_ = times; }
  /// k_n "auto": the softest stiffness it may reach (one force unit at the target overlap).
  double knFloor() const { return stiffness_.floor(); }
  const ContactLaw& contactLaw() const { return forceModel_.contact; }
  /// Spring history (valid on entries i < j of neighborList()).
  const ContactHistory& contacts() const { return live_.contacts; }
  const NeighborList& neighborList() const { return op_.list; }
  const Box& box() const { return live_.box; }
  /// The live configuration (its views are the engine's: handles, not copies).
  Configuration configuration() const;
  /// Non-affine velocities W (6N × 1: U − U∞, Ω − Ω∞ per particle).
  const View2<double>& velocities() const { return W_; }
  /// Σ W dt of the translations since clearDisplacement() (N × 3, internal units): divided by
  /// the elapsed time, the mean non-affine velocity of the window (paper, Fig. 4c).
  const View2<double>& nonaffineDisplacement() const { return displacement_; }
  void clearDisplacement();
  /// Contact number of non-rattlers (threshold contacts) and the contact count.
  ContactNetwork network(int threshold);
  /// Contact states (sticking, sliding, rolling-capped) as of the last velocity evaluation;
  /// interacting pairs at the current positions. Observing does not change the trajectory.
  ContactCensus census();
  /// The touching pairs at the current positions with their forces [internal units].
  ContactRecords forceNetwork();
  /// η_r = σ_xy/(η0 ⟨γ̇⟩) of a particle stress [run's units] over a mean rate [internal].
  double relativeViscosity(const Sym3& particleStress, double meanRate) const;
  /// σ_xy with the solvent's η0γ̇ [run's stress unit].
  double shearStress(const Sym3& particleStress, double rate) const;
  /// The internal rate of one unit of the reported rate (γ̇0, or the imposed γ̇ for F0 = 0).
  double rateUnit() const { return rateUnit_; }
  bool stressControlled() const { return imposedStress_.active(); }
  /// Stress control: the rate below which a run counts as shear-jammed [internal].
  double jamRate() const { return imposedStress_.jamRate(); }
  /// Converts an internal stress sum (not divided by V) to the run's stress unit.
  StressReport report(const StressParts& sums) const;

 private:
  void refreshNeighbors();
  /// k_n, and k_t, k_r in their ratios; the integrator's stiff rates scale with it.
  void setStiffness(double kn);
  /// The velocities of state `s` at time `at` (the step's start at time_, a stage later); its
  /// springs are constrained to their cones. With refactor false (the stages) the
  /// preconditioner keeps the start's DILU pivots: measured, the same CG iterations per solve
  /// and no sequential factorization pass.
  StepInfo solve(const State& s, double at, bool refactor = true);
  /// PCG on rhs_ into x (its initial guess: warmStart_) for time `at`; throws when it does
  /// not converge. `unit`: the columns' residual units (Preconditioner::
  /// solve's scale); `again`: the same solve continued (counted as a re-solve, not a solve).
  int solveVelocities(const View2<double>& x, double at, double& residual,
                      const ColumnScalars& unit = {}, bool again = false);
  /// The pair forces of `state` (its geometry in geom_) into rhs_(:, column), added or `set`;
  /// their virials, for the stress of the same evaluation.
  PairVirials pairForces(const State& state, int column, bool set);
  HydroStressSum hydroStress(const View2<double>& W, int column, double rate) const;
  double stepSize(const View2<double>& W, double& wMax) const;
  /// The largest contact slip speed of (W, rate) over `states`' active contacts, of the slips
  /// the step rule bounds (integrator.slip_bound; geometry geom_); 0 without friction.
  double boundedContactSlip(const View2<double>& W, double rate, const ContactStates& states) const;
  /// step = "error", friction acting: the longest step the springs' onsets, releases and the
  /// approaching pairs' touches allow (integrator.spring_onset, spring_release), from the
  /// step's start (W0_, the live springs and geometry); +∞ when none binds.
  double springStepBound() const;
  /// step = "error": dt·|U½ − U₀| (Euler's local error) of the midpoint step just solved,
  /// the largest over positions and the springs acting in the trial [a]; U₀ from keepStepStart.
  LocalError localError(const View2<double>& U, double rate, double dt, double rateAtStart);
  /// step = "error": keeps the step's first velocities, to measure and to redo the step from.
  void keepStepStart();
  /// step = "error": back to the first velocities and rate after a rejected corrector.
  void restoreStepStart(double rate, double rateChange);
  /// The trial state: the live one advanced by W over dt; with `fromStage`, its contacts those
  /// the last stage left in the trial (integrator.stage_contacts).
  void advance(const View2<double>& W, double rate, double dt, bool fromStage = false);
  /// The trial state becomes the live one (and the trial's buffers hold the old live state).
  void takeTrial();
  /// The trial's springs as a copy of the live ones, after the neighbor list changed (the
  /// entries j < i, which no advance writes, then stay equal in both).
  void resetTrialSprings();

  Params params_;
  State live_;  ///< the accepted state: box, positions, springs
  View1<double> radius_;
  double rate_ = 1;              ///< γ̇ in internal units
  double rateUnit_ = 1;          ///< internal rate per reported unit
  ImposedStress imposedStress_;  ///< shear.control = "stress": the rate that holds σ_xy
  double stressUnit_ = 1;        ///< internal stress per unit of the reported stress
  double strain_ = 0, time_ = 0;
  long steps_ = 0;
  /// step = "error": accepts, redoes and proposes steps; the steps it redid with a smaller dt.
  StepController control_;
  long rejectedSteps_ = 0;
  double lastStepSlip_ = -1;  ///< slip_source "last_step": the last step's slip; −1 = none yet
  long evaluations_ = 0;
  RedoCounts redoCounts_;
  RedoDiagnosis redoDiagnosis_;
  /// step = "error": classifies the trial just rejected (or, with the redo log on, logs an
  /// accepted one); reads the step's buffers and writes only the diagnosis's own.
  void diagnoseTrial(const View2<double>& U, double rate, double rate0, double dt, double error,
                     bool accepted);
  /// The step's scheme (integrator.method), and the evaluations it asks for in one step.
  std::unique_ptr<Integrator> integrator_;
  class StepStages;
  class Evaluation;     ///< a velocity evaluation as the shear controls see it (VelocitySolve)
  int lastStages_ = 0;  ///< rkc: the stages of the last step
  double largestRadius_ = 0;
  double driftSinceBuild_ = 0, strainSinceBuild_ = 0, cutoffMax_ = 0;
  StiffnessAdapter stiffness_;  ///< k_n "auto"
  bool needBuild_ = true;
  PairForceModel forceModel_;
  ResistanceOperator op_;
  Preconditioner precond_;
  CgWorkspace cgWork_;
  PairGeometries geom_;
  State trial_;  ///< a stage's state, or the step's end before it is taken
  View2<double> W_, rhs_;
  View2<double> W0_, dW_;       ///< step = "error": the step's first velocities, U½ − U₀
  View2<double> displacement_;  ///< N × 3 non-affine displacement since the last clear
  WarmStart warmStart_;         ///< where each solve starts
  /// Springs the configuration started with: carried into the first neighbor list, then dropped.
  std::vector<ContactSeed> seeds_;
  PhaseTimes* timing_ = nullptr;
};

}  // namespace shearjam
