// SPDX-License-Identifier: BSD-3-Clause
#include "sim/Simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "observables/Rattlers.hpp"
#include "sim/HostCopy.hpp"
#include "sim/StepKernels.hpp"
#include "sim/Units.hpp"
#include "solver/ConjugateGradient.hpp"
#include "solver/StressColumns.hpp"

namespace shearjam {
namespace {

/// solver.preconditioner → kind ("auto": SolverTraits).
PreconditionerKind preconditionerKind(choice::Preconditioner choice) {
  switch (choice) {
    case choice::Preconditioner::BlockJacobi:
      return PreconditionerKind::BlockJacobi;
    case choice::Preconditioner::Sgs:
      return PreconditionerKind::SymmetricGaussSeidel;
    case choice::Preconditioner::Dilu:
      return PreconditionerKind::Dilu;
    case choice::Preconditioner::Auto:
      break;
  }
  return SolverTraits<ExecSpace>::preconditioner;
}

/// solver.columns → column solve ("auto": the one given).
ColumnSolve columnSolve(choice::Columns choice, ColumnSolve automatic) {
  switch (choice) {
    case choice::Columns::Fused:
      return ColumnSolve::Fused;
    case choice::Columns::Sequential:
      return ColumnSolve::Sequential;
    case choice::Columns::Threads:
      return ColumnSolve::Threads;
    case choice::Columns::Team:
      return ColumnSolve::Team;
    case choice::Columns::Auto:
      break;
  }
  return automatic;
}

}  // namespace

Simulation::Simulation(const Params& p, Configuration c)
    : params_(p),
      config_(std::move(c)),
      control_(p.integrator),
      // The softest spring "auto" may use holds one force unit (F0, or the hydrodynamic
      // 6πη0a²γ̇) at the target overlap. Without this floor, a dilute flow whose few contacts
      // stay shallow (lubrication keeps them so) softens k_n without bound until the
      // contacts, and their friction, vanish.
      stiffness_(p, (p.physics.F0 > 0 ? p.physics.F0 : p.shear.rate) / p.physics.overlap_target,
                 config_.strain),
      precond_(preconditionerKind(p.solver.preconditioner)),
      warmStart_(p.solver.warm_start) {
  const auto& ph = params_.physics;
  const int N = static_cast<int>(config_.radius.extent(0));
  seeds_ = std::move(config_.springs);
  config_.springs.clear();
  integrator_ = makeIntegrator(params_.integrator, 6 * N);
  strain_ = config_.strain;
  // Units (docs/model.md): F0 > 0: force F0, rate γ̇0 = F0/(6πη0a²), stress σ0 = F0/(6πa²).
  // F0 = 0: force 6πη0a²γ̇, the rate is the imposed one, stress η0γ̇ = γ̇/(6π).
  // Under stress control γ̇ follows from the stress balance at every solve (docs/model.md
  // §Velocities).
  rateUnit_ = ph.F0 > 0 ? ph.F0 : params_.shear.rate;
  rate_ = params_.shear.rate * (ph.F0 > 0 ? ph.F0 : 1.0);
  const double forceUnit = rateUnit_;
  stressUnit_ = rateUnit_ / kSixPi;
  const bool stressControl = params_.shear.stressControlled();
  if (stressControl) {
    const double target = params_.shear.stress * stressUnit_;
    rate_ = target * kSixPi;  // the solvent's rate; replaced by the first solve
    imposedStress_ = ImposedStress(target, rate_ / params_.shear.jam_viscosity, 6 * N);
  }
  forceModel_.repulsion.F0 = ph.F0;
  forceModel_.repulsion.debyeLength = ph.debye_length;
  // The force and stress units stay F0 and F0/(6πa²) in every convention (LF_DEM's too).
  forceModel_.repulsion.radiusFactor =
      ph.repulsion_scaling == choice::RepulsionScaling::Derjaguin ? 2.0
      : ph.repulsion_scaling == choice::RepulsionScaling::Lfdem   ? 1.0
                                                                  : 0.0;
  forceModel_.repulsion.xiMax = ph.lub_cutoff;
  // k_n "auto": start where the typical force (the larger of F0 and the shear force scale)
  // overlaps by the target, then adapt (StiffnessAdapter).
  const double forceScale = stressControl ? ph.F0 * std::max(1.0, params_.shear.stress)
                                          : (ph.F0 > 0 ? std::max(ph.F0, 10 * rate_) : 10 * rate_);
  setStiffness(ph.knAuto() ? forceScale / ph.overlap_target : ph.kn * forceUnit);
  forceModel_.contact.muS = ph.mu_s;
  forceModel_.contact.muR = ph.mu_r;
  forceModel_.contact.criticalLoad = ph.critical_load * forceUnit;
  forceModel_.contact.meanRadiusSprings = ph.spring_scaling == choice::SpringScaling::MeanRadius;
  forceModel_.contact.rollingOverRadii = ph.rolling_lever == choice::RollingLever::Radii;
  forceModel_.contact.projectSprings = ph.spring_turning == choice::SpringTurning::Project;
  op_.radius = config_.radius;
  op_.sixPiEta = 1.0;
  op_.squeezeLog = ph.squeeze_log_term == choice::SqueezeLogTerm::Included;
  op_.contactLever = ph.stresslet_lever == choice::StressletLever::Contact;
  const choice::SweepOrder order = params_.solver.sweep_order;
  if (order == choice::SweepOrder::Colors) precond_.setDomains(0);
  if (order == choice::SweepOrder::Domains || order == choice::SweepOrder::Pipeline)
    precond_.setDomains(ExecSpace().concurrency());
  precond_.setPipelined(order == choice::SweepOrder::Pipeline);
  // "auto" keeps an explicit sweep order (threads would sweep one domain) with fused columns.
  precond_.setColumnSolve(
      columnSolve(params_.solver.columns, order == choice::SweepOrder::Auto
                                              ? SolverTraits<ExecSpace>::columnSolve(N)
                                              : ColumnSolve::Fused));
  const int columns = stressControl ? 2 : 1;
  if (params_.solver.pcg != choice::Pcg::Auto)
    precond_.setSplit(params_.solver.pcg == choice::Pcg::Eisenstat);
  forces_ = PartForces("Simulation::forces", N);
  W_ = View2<double>("Simulation::W", 6 * N, 1);
  rhs_ = View2<double>("Simulation::rhs", 6 * N, columns);
  x0_ = Positions("Simulation::x0", N);
  displacement_ = View2<double>("Simulation::displacement", N, 3);
  const double aMax = largestRadius(config_.radius);
  largestRadius_ = aMax;
  cutoffMax_ = 2 * aMax * (1 + 0.5 * ph.lub_cutoff) + params_.neighbor.skin;
  const Box& b = config_.box;
  if (std::min({b.Lx, b.Ly, b.Lz}) < 2 * cutoffMax_)
    throw InputError(fmt::format(
        "system.N = {}: the box ({:.2f} x {:.2f} x {:.2f} a) is narrower than twice the "
        "interaction range {:.2f} a; use more particles",
        N, b.Lx, b.Ly, b.Lz, cutoffMax_));
}

void Simulation::setStiffness(double kn) {
  const auto& ph = params_.physics;
  // The stiff modes are the springs': their rates scale with k_n.
  if (forceModel_.contact.kn > 0) integrator_->scaleStiffness(kn / forceModel_.contact.kn);
  forceModel_.contact.kn = kn;
  forceModel_.contact.kt = ph.kt_ratio * kn;
  forceModel_.contact.kr = ph.kr_ratio * kn;
}

void Simulation::refreshNeighbors() {
  // Relative displacement of two neighbors since the build, ≤ 2·drift + Δγ·(their y distance),
  // must stay below the skin to the end of the coming step (drift and Δγ ≤ disp_max per step).
  const double dMax = params_.integrator.disp_max;
  if (!needBuild_ && 2 * (driftSinceBuild_ + dMax) + (strainSinceBuild_ + dMax) * cutoffMax_ <
                         params_.neighbor.skin)
    return;
  PhaseScope timed(timing_, Phase::Neighbors);
  NeighborList old = op_.list;
  ContactStates oldState = contacts_.state;
  if (!seeds_.empty()) {  // the first build: the configuration's springs are the history
    seededHistory(seeds_, static_cast<int>(config_.radius.extent(0)), old, oldState);
    seeds_.clear();
  }
  buildNeighborList(config_.box, config_.x, config_.radius, params_.physics.lub_cutoff,
                    params_.neighbor.skin, op_.list);
  carryContactHistory(old, oldState, op_.list, contacts_);
  driftSinceBuild_ = strainSinceBuild_ = 0;
  needBuild_ = false;
}

StepInfo Simulation::solve(double at, bool refactor) {
  ProfilingRegion region("Simulation::solve");
  ++evaluations_;
  const auto& ph = params_.physics;
  {
    PhaseScope timed(timing_, Phase::Coefficients);
    computePairGeometry(config_.box, config_.x, config_.radius, op_.list, geom_);
    op_.update(geom_, ph.lub_cutoff, ph.lub_regularization);
  }
  {
    PhaseScope timed(timing_, Phase::Forces);
    constrainContacts(forceModel_.contact, op_.list, geom_, config_.radius, contacts_);
    computePairForces(forceModel_, config_.radius, op_.list, geom_, contacts_, forces_);
  }
  int bad = 0;
  {
    PhaseScope timed(timing_, Phase::Preconditioner);
    bad = precond_.update(op_, refactor);
  }
  if (bad > 0)
    throw SimulationError(
        fmt::format("strain {:.6f}: {} diagonal resistance blocks are not "
                    "positive definite",
                    strain_, bad));
  StepInfo info;
  StressParts stress;  // sums of the velocities solved for
  if (!imposedStress_.active()) {
    // b = R_FE:E∞ + F_R + F_C
    op_.affineForcing(geom_, rate_, rhs_, 0);
    setPairForces(forces_, rhs_, 0, true);
    warmStart_.guess(W_, at);
    info.cgIterations = solveVelocities(W_, at, info.cgResidual);
    PhaseScope timed(timing_, Phase::Stress);
    stress = computeStress(stressSum(W_, 0, rate_, true));
  } else {
    // Column A: unit-rate forcing; column B: F_R + F_C at rest (ImposedStress).
    op_.affineForcing(geom_, 1.0, rhs_, 0);
    setPairForces(forces_, rhs_, 1, false);
    const View2<double>& columns = imposedStress_.columns();
    warmStart_.guess(columns, at);
    const ImposedStress::Solved s = imposedStress_.solve(
        rhs_, rate_, config_.box.volume(), params_.solver.tolerance,
        [&](const ColumnScalars& unit, bool again, double& residual) {
          return solveVelocities(columns, at, residual, unit, again);
        },
        [&](int column, double rate, bool nonHydro) {
          PhaseScope timed(timing_, Phase::Stress);
          return computeStress(stressSum(columns, column, rate, nonHydro));
        },
        W_);
    info.cgIterations = s.cgIterations, info.cgResidual = s.cgResidual;
    info.rateIndependentStress = s.rateIndependentStress / stressUnit_;
    if (!s.converged)
      throw SimulationError(fmt::format(
          "strain {:.6f}, step {}: the stress-controlled velocities did not reach "
          "solver.tolerance = {:g} in {} solves (relative residual at most {:.3e}, rate {:.6g})",
          strain_, steps_, params_.solver.tolerance, s.passes, info.cgResidual, rate_));
    stress = s.stress;
  }
  const double worst = largestOverlap(geom_, op_.list.pairs);
  info.maxOverlap = worst;
  if (worst > params_.run.overlap_abort)
    throw UnusableState(
        fmt::format("strain {:.6f}, step {}: overlap {:.4f} a exceeds run.overlap_abort = {:g} "
                    "(k_n = {:.4g}); raise physics.kn or lower integrator.disp_max",
                    strain_, steps_, worst, params_.run.overlap_abort, forceModel_.contact.kn),
        info.cgIterations);
  info.rate = rate_;
  info.stress = report(stress);
  return info;
}

int Simulation::solveVelocities(const View2<double>& x, double at, double& residual,
                                const ColumnScalars& unit, bool again) {
  PhaseScope timed(timing_, Phase::Solve);
  const CgResult cg =
      precond_.solve(op_, rhs_, x, params_.solver.tolerance,
                     static_cast<int>(params_.solver.max_iterations), cgWork_, unit);
  if (!cg.converged)
    throw UnusableState(
        fmt::format("strain {:.6f}, step {}: PCG did not reach solver.tolerance = {:g} in "
                    "solver.max_iterations = {} (relative residual {:.3e})",
                    strain_, steps_, params_.solver.tolerance, params_.solver.max_iterations,
                    cg.residual),
        cg.iterations);
  residual = cg.residual;
  warmStart_.solved(at);
  if (timing_)
    (again ? ++timing_->resolves : ++timing_->solves), timing_->iterations += cg.iterations;
  return cg.iterations;
}

StressSum Simulation::stressSum(const View2<double>& W, int column, double rate,
                                bool nonHydro) const {
  StressSum sum;
  sum.radius = config_.radius;
  sum.list = op_.list;
  sum.geom = geom_;
  sum.lub = op_.pairs;
  sum.forces = forceModel_;
  sum.contacts = contacts_;
  sum.W = W;
  sum.column = column;
  sum.rate = rate;
  sum.sixPiEta = op_.sixPiEta;
  sum.nonHydro = nonHydro;
  sum.oneBody = params_.physics.one_body_stresslet == choice::OneBodyStresslet::Einstein;
  sum.touchingAsDipoles = op_.contactLever;
  sum.route = params_.physics.stresslet == choice::Stresslet::Resistance
                  ? StressletRoute::Resistance
                  : StressletRoute::Dipole;
  return sum;
}

StressReport Simulation::report(const StressParts& s) const {
  const double scale = 1 / (config_.box.volume() * stressUnit_);
  return {s.part[kHydro] * scale, s.part[kRepulsion] * scale, s.part[kContact] * scale};
}

double Simulation::relativeViscosity(const Sym3& particleStress, double meanRate) const {
  // σ_xy/(η0⟨γ̇⟩) = 1 (solvent) + σ_p,xy·unit/(η0⟨γ̇⟩), η0 = 1/(6π); under stress control the
  // numerator is the imposed σ at every step, so this is the paper's σ/(η0⟨γ̇⟩).
  return 1 + particleStress.xy * stressUnit_ * kSixPi / meanRate;
}

double Simulation::shearStress(const Sym3& particleStress, double rate) const {
  return particleStress.xy + rate / kSixPi / stressUnit_;
}

StepInfo Simulation::evaluate() {
  refreshNeighbors();
  return solve(time_);
}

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

void Simulation::advance(const View2<double>& W, double rate, double dt,
                         const ContactStates& from) {
  PhaseScope timed(timing_, Phase::Advance);
  Box after = config_.box;
  after.shear(rate * dt);
  advancePositions(after, x0_, W, rate, dt, config_.x);
  advanceContacts(op_.list, geom_, config_.radius, W, rate, dt, from, contacts_.state);
  config_.box = after;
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
  if (forceModel_.contact.frictional()) {
    // "displacement" bounds both slips whenever friction acts (slip_bound "friction", the
    // published runs' rule) or the sliding slip alone ("sliding", LF_DEM's rule); "error" those
    // of the springs that act (its error estimate holds the rest).
    const ContactLaw& c = forceModel_.contact;
    const Params::Integrator& in = params_.integrator;
    const bool both = !in.errorControlled() && in.slip_bound == choice::SlipBound::Friction;
    const bool rolling = in.errorControlled() ? c.muR > 0 : both;
    speed = std::max(speed, largestContactSlip(op_.list, geom_, config_.radius, W, rate_,
                                               contacts_.state, both || c.muS > 0, rolling));
  }
  return dMax / (speed > 0 ? speed : rateUnit_);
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
    return sliding || rolling ? largestContactSlip(op_.list, geom_, config_.radius, dW_, dRate,
                                                   contacts_.state, sliding, rolling, dt, cones)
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
                               double error, const Box& start, const ContactStates& from,
                               bool accepted) {
  PhaseScope timed(timing_, Phase::Advance);
  StepTrial t;
  t.list = &op_.list, t.history = &contacts_, t.law = &forceModel_.contact;
  t.radius = config_.radius, t.start = start, t.x0 = x0_, t.from = from, t.lastGeom = geom_;
  t.U = U, t.dU = dW_;  // localError's U − U₀
  t.rate = rate, t.rate0 = rate0, t.dt = dt, t.error = error, t.largestRadius = largestRadius_;
  t.coneBounded = params_.integrator.conesBoundStretches();
  const RedoRecord r = redoDiagnosis_.diagnose(t, !accepted);
  if (!accepted) ++redoCounts_[r.cause];
  redoDiagnosis_.log(steps_, strain_, lastStages_, control_.tolerance(), accepted, r);
}

/// The evaluations of one step, for its scheme: each from the step's start.
class Simulation::StepStages final : public StageEvaluator {
 public:
  StepStages(Simulation& sim, const Box& start, const ContactStates& from)
      : sim_(sim),
        start_(start),
        from_(from),
        rate_(sim.rate_),
        rateChange_(sim.imposedStress_.rateChange()) {}

  StepInfo evaluate(const View2<double>& V, double rate, double dt, double c) override {
    sim_.advance(V, rate, dt, from_);
    const StepInfo info = sim_.solve(sim_.time_ + c * dt, false);
    sim_.config_.box = start_;
    return info;
  }
  const View2<double>& velocities() const override { return sim_.W_; }
  double rate() const override { return sim_.rate_; }
  void resetVelocities() override { Kokkos::deep_copy(sim_.W_, sim_.W0_); }
  void backToStart() override {
    Kokkos::deep_copy(sim_.config_.x, sim_.x0_);
    Kokkos::deep_copy(sim_.contacts_.state, from_);
    sim_.restoreStepStart(rate_, rateChange_);
  }

 private:
  Simulation& sim_;
  const Box start_;
  const ContactStates from_;
  const double rate_, rateChange_;  ///< at the step's start
};

StepInfo Simulation::step() {
  ProfilingRegion region("Simulation::step");
  refreshNeighbors();
  const Box start = config_.box;
  Kokkos::deep_copy(x0_, config_.x);
  // Refactor every solver.refactor_interval steps (and at a new order, SymmetricGaussSeidel)
  StepInfo info = solve(time_, steps_ % params_.solver.refactor_interval == 0);
  double wMax = 0;
  double dt = stepSize(W_, wMax);
  auto requireFinite = [&](double speed) {
    if (!std::isfinite(speed) || !std::isfinite(rate_) || !std::isfinite(info.stress.total().xy))
      throw SimulationError(fmt::format(
          "strain {:.6f}, step {}: velocities, rate or stress are not finite", strain_, steps_));
  };
  requireFinite(wMax);
  ContactStates from = contacts_.state;  // Euler: advance the springs in place
  // The step's velocities and rate: Euler's U₀, the midpoint's U½, or the Chebyshev stages'
  // combination (x₀ + dt·U is the step's result in each).
  const View2<double>* U = &W_;
  double stepRate = rate_;
  if (integrator_->evaluatesStages()) {
    if (contactsStart_.extent(0) != contacts_.state.extent(0))
      contactsStart_ = ContactStates("Simulation::contactsStart", contacts_.state.extent(0));
    Kokkos::deep_copy(contactsStart_, contacts_.state);
    from = contactsStart_;
    const bool controlled = params_.integrator.errorControlled();
    const double rateAtStart = rate_, rateChangeAtStart = imposedStress_.rateChange();
    if (controlled) {
      keepStepStart();
      dt = control_.limit(dt);
    }
    StepStages stages(*this, start, from);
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
        config_.box = start;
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
        if (redoDiagnosis_.logging())
          diagnoseTrial(*U, stepRate, rateAtStart, dt, error, start, from, true);
        break;
      }
      if (rejected == StepController::kMaxRejections)
        throw SimulationError(fmt::format(
            "strain {:.6f}, step {}: the local error {:.3e} a stays above integrator.tolerance = "
            "{:g} after {} smaller steps (dt = {:.3e})",
            strain_, steps_, error, control_.tolerance(), StepController::kMaxRejections, dt));
      diagnoseTrial(*U, stepRate, rateAtStart, dt, error, start, from, false);
      redo(verdict.redoFactor);
    }
    info.cgIterations = iterations;
  }
  advance(*U, stepRate, dt, from);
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

ContactNetwork Simulation::network(int threshold) {
  computePairGeometry(config_.box, config_.x, config_.radius, op_.list, geom_);
  return contactNetwork(op_.list, geom_, static_cast<int>(config_.radius.extent(0)), threshold);
}

ContactCensus Simulation::census() {
  // States as of the last velocity evaluation: constraining them here would make the
  // trajectory depend on how often it is observed.
  computePairGeometry(config_.box, config_.x, config_.radius, op_.list, geom_);
  return contactCensus(op_.list, geom_, config_.radius, params_.physics.lub_cutoff,
                       contacts_.state);
}

void Simulation::clearDisplacement() {
  Kokkos::deep_copy(displacement_, 0.0);
}

ContactRecords Simulation::forceNetwork() {
  computePairGeometry(config_.box, config_.x, config_.radius, op_.list, geom_);
  return contactRecords(forceModel_.contact, op_.list, geom_, config_.radius, contacts_.state);
}

}  // namespace shearjam

namespace shearjam {
namespace {
/// Blocks as (n, row, column) host values, whatever the View's layout.
std::vector<double> blocksToHost(const BlockMatrices& m) {
  const auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), m);
  std::vector<double> out(36 * h.extent(0));
  for (size_t n = 0; n < h.extent(0); ++n)
    for (int q = 0; q < 6; ++q)
      for (int u = 0; u < 6; ++u) out[36 * n + 6 * q + u] = h(n, q, u);
  return out;
}
BlockMatrices blocksFromHost(const std::vector<double>& v, const char* label) {
  BlockMatrices m(std::string(label), v.size() / 36);
  auto h = Kokkos::create_mirror_view(m);
  for (size_t n = 0; n < h.extent(0); ++n)
    for (int q = 0; q < 6; ++q)
      for (int u = 0; u < 6; ++u) h(n, q, u) = v[36 * n + 6 * q + u];
  Kokkos::deep_copy(m, h);
  return m;
}
}  // namespace

SimulationState Simulation::state() const {
  SimulationState s;
  s.box = config_.box;
  const auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), config_.x);
  const int N = static_cast<int>(x.extent(0));
  s.x.resize(3 * static_cast<size_t>(N));
  for (int i = 0; i < N; ++i)
    for (int d = 0; d < 3; ++d) s.x[3 * i + d] = x(i, d);
  s.radius = toHostVector(config_.radius);
  s.strain = strain_, s.time = time_, s.rate = rate_, s.steps = steps_;
  s.evaluations = evaluations_;
  s.nextStep = control_.nextStep(), s.rejectedSteps = rejectedSteps_;
  s.redoCauses.assign(redoCounts_.n.begin(), redoCounts_.n.end());
  s.spectralRadius = integrator_->spectralRadius();
  s.rateChange = imposedStress_.rateChange();
  s.kn = forceModel_.contact.kn;
  s.strainAtAdaptation = stiffness_.window().start;
  s.overlapInWindow = stiffness_.window().overlap;
  s.driftSinceBuild = driftSinceBuild_, s.strainSinceBuild = strainSinceBuild_;
  s.needBuild = needBuild_ ? 1 : 0;
  if (!needBuild_) {
    s.offsets = toHostVector(op_.list.offsets);
    s.neighbors = toHostVector(op_.list.neighbors);
    s.neighbors.resize(static_cast<size_t>(op_.list.pairs));
    const auto c = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), contacts_.state);
    for (int k = 0; k < op_.list.pairs; ++k) {
      const ContactState& e = c(k);
      s.xi.insert(s.xi.end(), {e.xi.x, e.xi.y, e.xi.z});
      s.psi.insert(s.psi.end(), {e.psi.x, e.psi.y, e.psi.z});
      s.flags.push_back(e.flags);
    }
  }
  s.W = toHostVector(W_);
  if (imposedStress_.active()) s.parts = toHostVector(imposedStress_.columns());
  s.displacement = toHostVector(displacement_);
  const WarmStart::History history = warmStart_.history();
  s.solveHistory = history.held, s.solveTimes = history.times;
  s.previousSolution = history.previous;
  if (precond_.keptInverse().extent(0) > 0 && !needBuild_) {
    s.pivotInverse = blocksToHost(precond_.keptInverse());
    s.pivots = blocksToHost(precond_.keptPivots());
    s.pivotLayout = precond_.keptLayout();
  }
  return s;
}

void Simulation::restore(const SimulationState& s) {
  const int N = static_cast<int>(config_.radius.extent(0));
  if (s.particles() != N || s.x.size() != 3 * s.radius.size())
    throw std::runtime_error(
        fmt::format("state: {} particles, but this simulation has {}", s.particles(), N));
  config_.box = s.box;
  auto x = Kokkos::create_mirror_view(config_.x);
  for (int i = 0; i < N; ++i)
    for (int d = 0; d < 3; ++d) x(i, d) = s.x[3 * i + d];
  Kokkos::deep_copy(config_.x, x);
  fromHost(s.radius, config_.radius, "radius");
  strain_ = s.strain, time_ = s.time, rate_ = s.rate, steps_ = s.steps;
  evaluations_ = s.evaluations;
  control_.setNextStep(s.nextStep), rejectedSteps_ = s.rejectedSteps;
  redoCounts_ = RedoCounts{};
  // An older state's redos have no cause: the causes then sum to fewer than rejectedSteps_.
  if (s.redoCauses.size() == redoCounts_.n.size())
    std::copy(s.redoCauses.begin(), s.redoCauses.end(), redoCounts_.n.begin());
  imposedStress_.setRateChange(s.rateChange);
  setStiffness(s.kn);
  integrator_->setSpectralRadius(s.spectralRadius);  // after setStiffness, which rescales it
  stiffness_.setWindow({s.strainAtAdaptation, s.overlapInWindow});
  driftSinceBuild_ = s.driftSinceBuild, strainSinceBuild_ = s.strainSinceBuild;
  needBuild_ = s.needBuild != 0;
  if (!needBuild_) {
    const int pairs = static_cast<int>(s.neighbors.size());
    if (s.offsets.size() != static_cast<size_t>(N) + 1 || s.flags.size() != s.neighbors.size() ||
        s.xi.size() != 3 * s.neighbors.size() || s.psi.size() != s.xi.size())
      throw std::runtime_error("state: the neighbor list and contact arrays do not match");
    NeighborList list;
    list.offsets = View1<int>("NeighborList::offsets", N + 1);
    list.neighbors = View1<int>("NeighborList::neighbors", pairs);
    list.pairs = pairs;
    fromHost(s.offsets, list.offsets, "neighbor offsets");
    fromHost(s.neighbors, list.neighbors, "neighbors");
    ContactStates states("Contacts::state", pairs);
    auto h = Kokkos::create_mirror_view(states);
    for (int k = 0; k < pairs; ++k) {
      h(k).xi = Vec3{s.xi[3 * k], s.xi[3 * k + 1], s.xi[3 * k + 2]};
      h(k).psi = Vec3{s.psi[3 * k], s.psi[3 * k + 1], s.psi[3 * k + 2]};
      h(k).flags = s.flags[k];
    }
    Kokkos::deep_copy(states, h);
    op_.list = list;
    carryContactHistory(list, states, list, contacts_);  // same list: copies, finds mirrors
  }
  fromHost(s.W, W_, "velocities");
  fromHost(s.displacement, displacement_, "non-affine displacement");
  if (imposedStress_.active())
    fromHost(s.parts, imposedStress_.columns(), "stress-control velocities");
  warmStart_.setHistory({s.solveHistory, s.solveTimes, s.previousSolution},
                        imposedStress_.active() ? imposedStress_.columns() : W_);
  const size_t blocks = 36 * static_cast<size_t>(N);
  if (!needBuild_ && s.pivotInverse.size() == blocks &&
      (s.pivots.empty() || s.pivots.size() == blocks))
    precond_.keepFactorization(blocksFromHost(s.pivotInverse, "SGS::inverse"),
                               blocksFromHost(s.pivots, "SGS::pivot"), s.pivotLayout, op_.list);
}

}  // namespace shearjam
