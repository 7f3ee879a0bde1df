// SPDX-License-Identifier: BSD-3-Clause
#include "sim/Simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "observables/Rattlers.hpp"
#include "sim/ImposedRate.hpp"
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
      live_{c.box, c.x, {}},
      radius_(c.radius),
      control_(p.integrator),
      // The softest spring "auto" may use holds one force unit (F0, or the hydrodynamic
      // 6πη0a²γ̇) at the target overlap. Without this floor, a dilute flow whose few contacts
      // stay shallow (lubrication keeps them so) softens k_n without bound until the
      // contacts, and their friction, vanish.
      stiffness_(p, (p.physics.F0 > 0 ? p.physics.F0 : p.shear.rate) / p.physics.overlap_target,
                 c.strain),
      precond_(preconditionerKind(p.solver.preconditioner)),
      warmStart_(p.solver.warm_start) {
  const auto& ph = params_.physics;
  const int N = static_cast<int>(radius_.extent(0));
  seeds_ = std::move(c.springs);
  integrator_ = makeIntegrator(params_.integrator, 6 * N);
  strain_ = c.strain;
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
  op_.radius = radius_;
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
  W_ = View2<double>("Simulation::W", 6 * N, 1);
  rhs_ = View2<double>("Simulation::rhs", 6 * N, columns);
  trial_.x = Positions("Simulation::trialX", N);
  displacement_ = View2<double>("Simulation::displacement", N, 3);
  const double aMax = largestRadius(radius_);
  largestRadius_ = aMax;
  cutoffMax_ = 2 * aMax * (1 + 0.5 * ph.lub_cutoff) + params_.neighbor.skin;
  const Box& b = live_.box;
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
  // The trial's springs are dropped while the old and the new history are both held, and
  // made again after: one list's worth of springs fewer at the peak.
  trial_.contacts = ContactHistory{};
  {
    NeighborList old = op_.list;
    ContactStates oldState = live_.contacts.state;
    if (!seeds_.empty()) {  // the first build: the configuration's springs are the history
      seededHistory(seeds_, static_cast<int>(radius_.extent(0)), old, oldState);
      seeds_.clear();
    }
    buildNeighborList(live_.box, live_.x, radius_, params_.physics.lub_cutoff,
                      params_.neighbor.skin, op_.list);
    carryContactHistory(old, oldState, op_.list, live_.contacts);
  }
  resetTrialSprings();
  driftSinceBuild_ = strainSinceBuild_ = 0;
  needBuild_ = false;
}

Configuration Simulation::configuration() const {
  Configuration c;
  c.box = live_.box, c.x = live_.x, c.radius = radius_, c.strain = strain_;
  return c;
}

/// The engine's side of one velocity evaluation of `state` at time `at`, for the shear controls.
class Simulation::Evaluation final : public VelocitySolve {
 public:
  Evaluation(Simulation& sim, const State& state, double at) : sim_(sim), state_(state), at_(at) {}
  const View2<double>& rhs() const override { return sim_.rhs_; }
  void affineForcing(double rate, int column) override {
    sim_.op_.affineForcing(sim_.geom_, rate, sim_.rhs_, column);
  }
  PairVirials pairForces(int column, bool set) override {
    return sim_.pairForces(state_, column, set);
  }
  void guess(const View2<double>& x) override { sim_.warmStart_.guess(x, at_); }
  int solve(const View2<double>& x, const ColumnScalars& unit, bool again,
            double& residual) override {
    return sim_.solveVelocities(x, at_, residual, unit, again);
  }
  StressParts stress(const View2<double>& x, int column, double rate,
                     const PairVirials* pairs) override {
    PhaseScope timed(sim_.timing_, Phase::Stress);
    return computeStress(sim_.hydroStress(x, column, rate), pairs);
  }

 private:
  Simulation& sim_;
  const State& state_;
  const double at_;
};

StepInfo Simulation::solve(const State& state, double at, bool refactor) {
  ProfilingRegion region("Simulation::solve");
  ++evaluations_;
  const auto& ph = params_.physics;
  {
    PhaseScope timed(timing_, Phase::Coefficients);
    computePairGeometry(state.box, state.x, radius_, op_.list, geom_);
    op_.update(geom_, ph.lub_cutoff, ph.lub_regularization);
  }
  {
    PhaseScope timed(timing_, Phase::Forces);
    constrainContacts(forceModel_.contact, op_.list, geom_, radius_, state.contacts);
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
  Evaluation v(*this, state, at);
  if (!imposedStress_.active()) {
    stress = ImposedRate::solve(v, rate_, W_, info.cgIterations, info.cgResidual);
  } else {
    const ImposedStress::Solved s =
        imposedStress_.solve(v, rate_, state.box.volume(), params_.solver.tolerance, W_);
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

PairVirials Simulation::pairForces(const State& state, int column, bool set) {
  PhaseScope timed(timing_, Phase::Forces);
  return addPairForces(forceModel_, radius_, op_.list, geom_, state.contacts, rhs_, column, set);
}

HydroStressSum Simulation::hydroStress(const View2<double>& W, int column, double rate) const {
  HydroStressSum sum;
  sum.radius = radius_;
  sum.list = op_.list;
  sum.geom = geom_;
  sum.lub = op_.pairs;
  sum.W = W;
  sum.column = column;
  sum.rate = rate;
  sum.sixPiEta = op_.sixPiEta;
  sum.oneBody = params_.physics.one_body_stresslet == choice::OneBodyStresslet::Einstein;
  sum.touchingAsDipoles = op_.contactLever;
  sum.route = params_.physics.stresslet == choice::Stresslet::Resistance
                  ? StressletRoute::Resistance
                  : StressletRoute::Dipole;
  return sum;
}

StressReport Simulation::report(const StressParts& s) const {
  const double scale = 1 / (live_.box.volume() * stressUnit_);
  StressReport r;
  for (int p = 0; p < kStressParts; ++p) r.part[p] = s.part[p] * scale;
  return r;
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
  return solve(live_, time_);
}

ContactNetwork Simulation::network(int threshold) {
  computePairGeometry(live_.box, live_.x, radius_, op_.list, geom_);
  return contactNetwork(op_.list, geom_, static_cast<int>(radius_.extent(0)), threshold);
}

ContactCensus Simulation::census() {
  // States as of the last velocity evaluation: constraining them here would make the
  // trajectory depend on how often it is observed.
  computePairGeometry(live_.box, live_.x, radius_, op_.list, geom_);
  return contactCensus(op_.list, geom_, radius_, params_.physics.lub_cutoff, live_.contacts.state);
}

void Simulation::clearDisplacement() {
  Kokkos::deep_copy(displacement_, 0.0);
}

ContactRecords Simulation::forceNetwork() {
  computePairGeometry(live_.box, live_.x, radius_, op_.list, geom_);
  return contactRecords(forceModel_.contact, op_.list, geom_, radius_, live_.contacts.state);
}

}  // namespace shearjam
