// SPDX-License-Identifier: BSD-3-Clause
// integrator.step = "error": the embedded Euler–midpoint estimate chooses the step. Its
// trajectory converges to a fine fixed-displacement one as the tolerance falls, it redoes steps
// whose error is too large, and it is refused without the midpoint or Runge–Kutta–Chebyshev
// scheme it measures with (rkc: the same convergence, and refused without step = "error"), under
// either error model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "TestSystems.hpp"
#include "config/Params.hpp"
#include "physics/Lubrication.hpp"
#include "sim/Chebyshev.hpp"
#include "sim/Simulation.hpp"

using namespace shearjam;

namespace {

/// A frictional, repulsive, rate-controlled suspension at φ = 0.45 (contacts and slips both act).
Params frictionalRate() {
  Params p;
  p.system.N = 80;
  p.system.phi = 0.45;
  p.system.seed = 3;
  p.shear.control = choice::Control::Rate;
  p.shear.rate = 10;
  p.physics.mu_s = 1;
  p.physics.mu_r = 0.5;
  p.physics.kn = 1e4;
  p.integrator.method = choice::Method::Midpoint;
  return p;
}

struct Trajectory {
  std::vector<double> displacement;  ///< non-affine, N × 3, at the common time
  long steps = 0, rejected = 0;
};

/// Runs to time `until` and returns the non-affine displacements there: the last step passes
/// `until`, and D(until) = D(t) − (t − until) U(t), an O(dt²) correction.
Trajectory runTo(const Params& p, double until) {
  Simulation sim(p, generatePacking(p.system));
  while (sim.state().time < until) sim.step();
  const SimulationState s = sim.state();
  const size_t N = s.radius.size();
  Trajectory t;
  t.displacement = s.displacement;
  for (size_t i = 0; i < N; ++i)
    for (size_t d = 0; d < 3; ++d) t.displacement[d * N + i] -= (s.time - until) * s.W[6 * i + d];
  t.steps = s.steps, t.rejected = s.rejectedSteps;
  return t;
}

double largestDifference(const Trajectory& a, const Trajectory& b) {
  const size_t N = a.displacement.size() / 3;
  double worst = 0;
  for (size_t i = 0; i < N; ++i) {
    double d2 = 0;
    for (size_t d = 0; d < 3; ++d) {
      const double d1 = a.displacement[d * N + i] - b.displacement[d * N + i];
      d2 += d1 * d1;
    }
    worst = std::max(worst, std::sqrt(d2));
  }
  return worst;
}

/// Strain 0.02 (time 0.002 at γ̇ = 10 in the force unit's rate). The reference takes steps of
/// at most 2e-5 a (~50 times finer than the default); error-controlled runs of `method` at
/// 1e-5 and 1e-7 a must approach it, the tighter closer, and the looser with fewer steps; each
/// stays within the sum of its steps' local errors, steps × tol, and even the tight one takes
/// fewer steps than the reference.
void expectApproachesTheFineTrajectory(const std::string& method, std::int64_t stages = 6,
                                       const std::string& errorModel = "smooth",
                                       const std::string& springOnset = "bounded",
                                       const std::string& springRelease = "bounded") {
  Params fine = frictionalRate();
  fine.integrator.disp_max = 2e-5;
  const double until = 0.02 / fine.shear.rate;
  const Trajectory reference = runTo(fine, until);

  Params loose = frictionalRate();
  loose.integrator.method = *choice::parse<choice::Method>(method);
  loose.integrator.stages = stages;
  loose.integrator.step = choice::StepRule::Error;
  loose.integrator.disp_max = 0.05;
  loose.integrator.tolerance = 1e-5;
  loose.integrator.error_model = *choice::parse<choice::ErrorModel>(errorModel);
  loose.integrator.spring_onset = *choice::parse<choice::SpringOnset>(springOnset);
  loose.integrator.spring_release = *choice::parse<choice::SpringRelease>(springRelease);
  Params tight = loose;
  tight.integrator.tolerance = 1e-7;
  const Trajectory a = runTo(loose, until), b = runTo(tight, until);
  const double errLoose = largestDifference(a, reference),
               errTight = largestDifference(b, reference);
  EXPECT_LT(errTight, errLoose) << method << ": a tighter tolerance follows the fine run closer";
  EXPECT_LT(errTight, b.steps * tight.integrator.tolerance) << method;
  EXPECT_LT(errLoose, a.steps * loose.integrator.tolerance) << method;
  EXPECT_LT(a.steps, b.steps) << method;
  EXPECT_LT(b.steps, reference.steps) << method << ": even the tight run beats the fine step";
  // How far the trajectories move at all: the differences above must be small against it.
  double moved = 0;
  for (double v : reference.displacement) moved = std::max(moved, std::fabs(v));
  EXPECT_GT(moved, 100 * errTight) << method;
}

}  // namespace

TEST(StepControl, ConvergesToTheFineFixedDisplacementTrajectory) {
  // Measured: 3310 fine steps; 44 and 436 controlled ones, 2.7e-5 and 7.0e-7 a from the fine
  // trajectory.
  expectApproachesTheFineTrajectory("midpoint");
}

TEST(StepControl, HeunConvergesToTheFineTrajectory) {
  // integrator.method = "heun" (LF_DEM's predictor–corrector): U₁ at Y₀ + dt·U₀, then
  // Y₀ + dt·(U₀ + U₁)/2; the same convergence under error control as the midpoint's.
  expectApproachesTheFineTrajectory("heun");
}

TEST(StepControl, RungeKuttaChebyshevConvergesToTheFineTrajectory) {
  // integrator.method = "rkc" (6 stages): its stages are built from the same advance as the
  // midpoint's step. Measured: 49 steps (9 redone) at 1e-5, 7.4e-6 a from the fine
  // trajectory; 447 (17) at 1e-7, 2.4e-7 a.
  expectApproachesTheFineTrajectory("rkc");
}

TEST(StepControl, RungeKuttaChebyshevWithAutoStagesConvergesToTheFineTrajectory) {
  // stages "auto": each step's stages from the estimated spectral radius.
  expectApproachesTheFineTrajectory("rkc", 0);
}

TEST(StepControl, TheStiffErrorModelConvergesToTheFineTrajectory) {
  // error_model = "stiff": each spring's stretch term at most its cone's diameter, redos as if
  // the error were O(dt). Positions and the rate are still measured in full, so it converges.
  expectApproachesTheFineTrajectory("rkc", 0, "stiff");
}

TEST(StepControl, TheConesErrorModelConvergesToTheFineTrajectory) {
  // error_model = "cones": the stiff model's bound, the O(dt) redo only where a spring with a
  // finite cone (here every one: μs = 1, μr = 0.5) sets the error.
  expectApproachesTheFineTrajectory("rkc", 0, "cones");
}

namespace {
/// frictionalRate() with {μs, μr}, stepped by rkc under error control at 1e-5 (disp_max 0.05).
Params errorControlledRkc(double muS, double muR) {
  Params p = frictionalRate();
  p.physics.mu_s = muS, p.physics.mu_r = muR;
  p.integrator.method = choice::Method::Rkc;
  p.integrator.step = choice::StepRule::Error;
  p.integrator.disp_max = 0.05;
  p.integrator.tolerance = 1e-5;
  return p;
}

void expectBitForBit(const Trajectory& a, const Trajectory& b) {
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.rejected, b.rejected);
  EXPECT_EQ(a.displacement, b.displacement);
}
}  // namespace

TEST(StepControl, TheConesErrorModelIsTheSmoothOneAtInfiniteFriction) {
  // μs = μr = ∞: no spring has a finite cone, the cones bound nothing, and every redo takes
  // the O(dt²) factor: the same trajectory as "smooth", bit for bit. At μs = 1 they part.
  for (const double mu : {kInfinity, 1.0}) {
    Params p = errorControlledRkc(mu, mu);
    p.integrator.spring_onset = choice::SpringOnset::Free;  // "bounded" leaves no redo at μ = 1
    p.integrator.error_model = choice::ErrorModel::Smooth;
    const Trajectory smooth = runTo(p, 0.01 / p.shear.rate);
    p.integrator.error_model = choice::ErrorModel::Cones;
    const Trajectory cones = runTo(p, 0.01 / p.shear.rate);
    EXPECT_GT(smooth.rejected, 0) << "redos must occur for the test to say something";
    if (std::isinf(mu)) {
      expectBitForBit(cones, smooth);
    } else {
      EXPECT_NE(cones.displacement, smooth.displacement) << "finite cones must change the steps";
    }
    std::printf("mu %g: smooth %ld steps (%ld redone), cones %ld (%ld)\n", mu, smooth.steps,
                smooth.rejected, cones.steps, cones.rejected);
  }
}

TEST(StepControl, ASpringsFirstLoadingStepIsBounded) {
  // spring_onset "bounded" against "free", at μs = 1, μr = 0.5 and at μs = μr = ∞ (whose
  // infinite cones count since session 33): the steps where springs first load are shorter,
  // and fewer steps are redone.
  for (const double mu : {kInfinity, 1.0}) {
    Params p = errorControlledRkc(mu, std::isinf(mu) ? mu : 0.5);
    p.integrator.spring_onset = choice::SpringOnset::Free;
    const Trajectory free = runTo(p, 0.01 / p.shear.rate);
    p.integrator.spring_onset = choice::SpringOnset::Bounded;
    const Trajectory bounded = runTo(p, 0.01 / p.shear.rate);
    EXPECT_GT(free.rejected, 0) << "redos must occur for the test to say something";
    EXPECT_LT(bounded.rejected, free.rejected) << mu;
    std::printf("mu_s %g: free %ld steps (%ld redone), bounded %ld (%ld)\n", mu, free.steps,
                free.rejected, bounded.steps, bounded.rejected);
  }
}

TEST(StepControl, AStepEndsSoonAfterAnApproachingPairsPredictedTouch) {
  // spring_onset "touches" against "bounded" at μs = μr = ∞ (case 4's friction, where touches
  // caused a fifth of the redos): fewer steps redone.
  Params p = errorControlledRkc(kInfinity, kInfinity);
  p.integrator.spring_onset = choice::SpringOnset::Bounded;
  const Trajectory bounded = runTo(p, 0.2 / p.shear.rate);  // long enough for ~20 redos
  p.integrator.spring_onset = choice::SpringOnset::Touches;
  const Trajectory touches = runTo(p, 0.2 / p.shear.rate);
  EXPECT_GT(bounded.rejected, 0) << "redos must occur for the test to say something";
  EXPECT_LT(touches.rejected, bounded.rejected);
  std::printf("bounded %ld steps (%ld redone), touches %ld (%ld)\n", bounded.steps,
              bounded.rejected, touches.steps, touches.rejected);
}

TEST(StepControl, AStepEndsSoonAfterALoadedSpringsPredictedRelease) {
  // spring_release "bounded" against "free" at μs = μr = ∞, where a parting pair's spring
  // forces vanish at once, inside the step that carries it past h = 0: fewer redos. (Onsets
  // "free": bounded, they leave nothing to redo in this short run.)
  Params p = errorControlledRkc(kInfinity, kInfinity);
  p.integrator.spring_onset = choice::SpringOnset::Free;
  p.integrator.spring_release = choice::SpringRelease::Free;
  const Trajectory free = runTo(p, 0.01 / p.shear.rate);
  p.integrator.spring_release = choice::SpringRelease::Bounded;
  const Trajectory bounded = runTo(p, 0.01 / p.shear.rate);
  EXPECT_GT(free.rejected, 0) << "redos must occur for the test to say something";
  EXPECT_LT(bounded.rejected, free.rejected);
  EXPECT_NE(bounded.displacement, free.displacement);
  std::printf("free %ld steps (%ld redone), bounded %ld (%ld)\n", free.steps, free.rejected,
              bounded.steps, bounded.rejected);
}

TEST(StepControl, FreeSpringOnsetsAndReleasesConvergeToTheFineTrajectory) {
  // spring_onset and spring_release "free" (the defaults before sessions 32 and 33; the tests
  // above run "bounded").
  expectApproachesTheFineTrajectory("rkc", 0, "cones", "free", "free");
}

namespace {
/// Rate control, frictionless, rkc with stages "auto" at tolerance 1e-3.
Params autoStagesRate() {
  Params p;
  p.shear.control = choice::Control::Rate;
  p.physics.mu_s = 0;
  p.physics.mu_r = 0;
  p.integrator.method = choice::Method::Rkc;
  p.integrator.stages = 0;
  p.integrator.step = choice::StepRule::Error;
  p.integrator.disp_max = 0.05;
  p.integrator.tolerance = 1e-3;
  return p;
}
}  // namespace

TEST(StepControl, SpectralRadiusOfATouchingPairIsItsSpringOverItsSqueezeResistance) {
  // Two spheres of radius a = 1 overlapping by 1e-4 a along the vorticity axis, frictionless
  // and without repulsion (F0 = 0), in a box too large for images: the one stiff mode is the
  // normal spring against the squeeze. With U_1 = −U_2 = u d, drag a u and lubrication
  // X (U_1 − U_2) (X = 6πηa [X^A_1/(ξ+δ) + X^A_2 log(1/(ξ+δ))], held at ξ = 0 in contact)
  // balance the spring −k_n o, and do/dt = 2u: λ = −2 k_n / (a + 2X) (internal units, 6πη = 1).
  Params p = autoStagesRate();
  p.physics.F0 = 0;
  p.physics.kn = 1e4;
  const Configuration c = test::spheres({Vec3{10, 10, 9}, Vec3{10, 10, 11 - 1e-4}}, 1.0, 20);
  const double delta = p.physics.lub_regularization;
  const double X = resistanceCoefficient(Resistance::XA_inv, 1) / delta +
                   resistanceCoefficient(Resistance::XA_log, 1) * std::log(1 / delta);
  const double expected = 2 * p.physics.kn / (1 + 2 * X);
  Simulation sim(p, c);
  const StepInfo info = sim.step();
  EXPECT_NEAR(sim.spectralRadius(), expected, 1e-3 * expected);
  // The fewest stages whose interval holds 1.2 dt ρ.
  const int s = sim.lastStages();
  const double need = 1.2 * info.dt * sim.spectralRadius();
  EXPECT_GE(chebyshevStabilityBound(s), need) << s;
  if (s > 2) {
    EXPECT_LT(chebyshevStabilityBound(s - 1), need) << s;
  }
  EXPECT_GT(need, chebyshevStabilityBound(2)) << "the test must need more than 2 stages";
}

TEST(StepControl, AutoStagesWithoutAnyStiffnessTakeTwoStagesAndEstimateOnce) {
  // One sphere in shear: the velocities do not depend on the state (J = 0). The estimate
  // (one probe solve, whose response is nothing) counts as made, so it is not repeated every
  // step; the steps take the fewest stages, 2: 1 + 2 × 10 solves in 10 steps.
  Params p = autoStagesRate();
  p.physics.F0 = 1;
  Simulation sim(p, test::spheres({Vec3{5, 7, 3}}, 1.0, 20));
  PhaseTimes times;
  sim.timePhases(&times);
  for (int k = 0; k < 10; ++k) sim.step();
  EXPECT_EQ(sim.lastStages(), 2);
  EXPECT_GT(sim.spectralRadius(), 0);
  EXPECT_LT(sim.spectralRadius(), 1e-300);
  EXPECT_EQ(sim.rejectedSteps(), 0);
  EXPECT_EQ(times.solves, 21);
}

TEST(StepControl, NoStepIsLongerInStrainThanAnOutputInterval) {
  // One sphere in shear has no error to hold its steps back (J = 0): disp_max = 0.05 alone
  // would allow 0.05 of strain per step. Bounded by run.output_strain, every step here is
  // 0.002 long (γ̇ = 1), so every output interval has a step of its own.
  Params p = autoStagesRate();
  p.physics.F0 = 1;
  p.run.output_strain = 0.002;
  Simulation sim(p, test::spheres({Vec3{5, 7, 3}}, 1.0, 20));
  for (int k = 0; k < 10; ++k) {
    const StepInfo s = sim.step();
    EXPECT_NEAR(s.rate * s.dt, p.run.output_strain, 1e-12) << "step " << k;
  }
}

TEST(StepControl, RedoesAStepWhoseErrorExceedsTheTolerance) {
  // A bound of 0.05 a per step with a tolerance of 1e-8 a: the first step tried (the bound's)
  // is far too long, so it is redone smaller, and the controller's proposal then holds it.
  Params p = frictionalRate();
  p.integrator.step = choice::StepRule::Error;
  p.integrator.disp_max = 0.05;
  p.integrator.tolerance = 1e-8;
  p.integrator.spring_onset = choice::SpringOnset::Free;  // the packing's springs would bound it
  Params bound = p;
  bound.integrator.tolerance = 0.1;  // the error never binds: the step is the bound's
  Simulation sim(p, generatePacking(p.system)), free(bound, generatePacking(bound.system));
  const StepInfo first = sim.step(), unbound = free.step();
  EXPECT_GT(sim.rejectedSteps(), 0);
  EXPECT_EQ(free.rejectedSteps(), 0);
  EXPECT_LT(first.dt, 0.2 * unbound.dt) << "each redo shrinks by 0.2 at least";
  const long rejected = sim.rejectedSteps();
  for (int k = 0; k < 20; ++k) sim.step();
  EXPECT_LE(sim.rejectedSteps() - rejected, 5) << "the proposal after an accepted step holds";
}

TEST(StepControl, EachSchemeCountsItsVelocityEvaluations) {
  // Euler solves once per step, the midpoint twice; rkc with 6 stages solves 6 times per step
  // and 5 more per redone trial (the step's first solve is kept).
  auto evaluations = [](Params p, long& steps, long& rejected) {
    Simulation sim(p, generatePacking(p.system));
    for (int k = 0; k < 12; ++k) sim.step();
    steps = sim.steps(), rejected = sim.rejectedSteps();
    return sim.evaluations();
  };
  long steps = 0, rejected = 0;
  Params euler = frictionalRate();
  euler.integrator.method = choice::Method::Euler;
  euler.integrator.step = choice::StepRule::Displacement;
  EXPECT_EQ(evaluations(euler, steps, rejected), steps);
  Params midpoint = frictionalRate();
  midpoint.integrator.step = choice::StepRule::Displacement;
  EXPECT_EQ(evaluations(midpoint, steps, rejected), 2 * steps);
  Params rkc = frictionalRate();
  rkc.integrator.method = choice::Method::Rkc;
  rkc.integrator.stages = 6;
  rkc.integrator.step = choice::StepRule::Error;
  rkc.integrator.disp_max = 0.05;
  rkc.integrator.tolerance = 1e-5;
  rkc.integrator.spring_onset = choice::SpringOnset::Free;  // "bounded" redoes none here
  const long n = evaluations(rkc, steps, rejected);
  EXPECT_GT(rejected, 0) << "the count of redone trials is tested too";
  EXPECT_EQ(n, 6 * steps + 5 * rejected);
}

TEST(StepControl, UnderLfdemsSlipBoundTheDisplacementRuleLeavesTheRollingSlipAlone) {
  // step = "displacement" bounds the sliding and the rolling slip whenever friction acts
  // (slip_bound "friction"); "sliding" (LF_DEM's rule, System::adaptTimeStep) the sliding slip
  // alone. At mu_r = 0, where contacts roll freely, it takes longer steps (measured: 303
  // against 454 to strain 0.1; at mu_r = 0.5 both took 408, the rolling slip held small by its
  // spring); without friction no slip bounds a step: the same trajectory, bit for bit.
  for (const double muS : {0.0, 1.0}) {
    Params p = frictionalRate();
    p.system.phi = 0.52, p.physics.F0 = 0, p.shear.rate = 1;  // crowded: contacts roll
    p.physics.mu_s = muS, p.physics.mu_r = 0;
    p.integrator.step = choice::StepRule::Displacement;
    p.integrator.disp_max = 1e-3;
    const double until = 0.1 / p.shear.rate;
    const Trajectory friction = runTo(p, until);
    p.integrator.slip_bound = choice::SlipBound::Sliding;
    const Trajectory sliding = runTo(p, until);
    if (p.physics.mu_s == 0) {
      EXPECT_EQ(sliding.steps, friction.steps);
      EXPECT_EQ(sliding.displacement, friction.displacement);
    } else {
      EXPECT_LT(sliding.steps, friction.steps) << "the rolling slip must have bounded steps";
    }
    std::printf("mu_s %g, mu_r %g: %ld steps (friction), %ld (sliding)\n", p.physics.mu_s,
                p.physics.mu_r, friction.steps, sliding.steps);
  }
}

TEST(StepControl, HeunWithoutErrorControlStepsWithTheMeanOfItsTwoVelocities) {
  // Heun's step under the displacement rule is x₀ + dt (U₀ + U₁)/2, with U₁ the velocities at
  // Euler's x₀ + dt U₀. Euler's first two steps give both independently: its first step is dt
  // U₀ (the same dt: the same state and rule), its second dt₂ U₁. The non-affine displacements
  // agree to the solves' tolerance (1e-8 relative residual; measured 1e-16: the warm starts
  // happen to agree here). (Until session 36, without error control U₀ was overwritten by U₁'s
  // solve, and the step was x₀ + dt U₁, which is stable to half Heun's step.)
  Params p = frictionalRate();
  test::displacementSteps(p, choice::Method::Heun);
  Simulation heun(p, generatePacking(p.system));
  const double dt = heun.step().dt;
  const std::vector<double> Dh = heun.state().displacement;
  p.integrator.method = choice::Method::Euler;
  Simulation euler(p, generatePacking(p.system));
  ASSERT_EQ(euler.step().dt, dt);
  const std::vector<double> D1 = euler.state().displacement;  // dt U₀
  const double dt2 = euler.step().dt;
  const std::vector<double> D2 = euler.state().displacement;  // dt U₀ + dt₂ U₁
  double largest = 0, worst = 0, fromU1 = 0;
  for (size_t k = 0; k < Dh.size(); ++k) {
    const double dtU1 = dt / dt2 * (D2[k] - D1[k]);
    largest = std::max(largest, std::fabs(Dh[k]));
    worst = std::max(worst, std::fabs(Dh[k] - 0.5 * (D1[k] + dtU1)));
    fromU1 = std::max(fromU1, std::fabs(Dh[k] - dtU1));
  }
  std::printf("worst %.3g, from U1 %.3g of the largest\n", worst / largest, fromU1 / largest);
  EXPECT_LT(worst, 1e-6 * largest);
  EXPECT_GT(fromU1, 1e-4 * largest)  // measured 5.3e-4
      << "U₀ and U₁ must differ for the test to tell them apart";
}

TEST(StepControl, FromTheLastStepsVelocitiesHeunsSlipBoundLetsStickingSpringsStepFarther) {
  // slip_source "last_step" (LF_DEM's rule) bounds the slip of the velocities the last step
  // moved with: Heun's mean (U₀ + U₁)/2, in which a stiff sticking spring's overshoot cancels,
  // so it allows longer steps than the slip at the step's start (measured: 134 against 148 to
  // time 0.1). Its first step has no last step and is the same. Without friction no slip
  // bounds a step: the same trajectory, bit for bit.
  for (const double muS : {0.0, 1.0}) {
    // Case A of the LF_DEM comparison (docs/validation/lfdem/dynamic), at N = 100
    Params p = test::frictionalStressParams(100, 0.5);
    p.physics.conventions = choice::Conventions::Lfdem;
    presetConventions(p);
    p.physics.mu_s = muS, p.physics.mu_r = 0, p.physics.kn = 1e4;
    test::displacementSteps(p, choice::Method::Heun);
    p.integrator.slip_bound = choice::SlipBound::Sliding;
    Simulation startOne(p, generatePacking(p.system));
    const double firstStart = startOne.step().dt;
    const Trajectory start = runTo(p, 0.1);
    p.integrator.slip_source = choice::SlipSource::LastStep;
    Simulation lastOne(p, generatePacking(p.system));
    EXPECT_EQ(lastOne.step().dt, firstStart) << "mu_s " << muS;
    const Trajectory last = runTo(p, 0.1);
    if (muS == 0) {
      EXPECT_EQ(last.steps, start.steps);
      EXPECT_EQ(last.displacement, start.displacement);
    } else {
      EXPECT_LT(last.steps, start.steps) << "the mean's smaller slip must allow longer steps";
    }
    std::printf("mu_s %g: %ld steps (start), %ld (last_step)\n", muS, start.steps, last.steps);
  }
}

TEST(StepControl, TheStagesContactsChangeOnlyTheSprings) {
  // stage_contacts "stage" and "stage_breaks" change which springs the final advance integrates:
  // without friction there are none, and the trajectory is the same bit for bit; with friction
  // it is another.
  for (const double muS : {0.0, 1.0}) {
    Params p = test::frictionalStressParams(100, 0.5);
    p.physics.mu_s = muS, p.physics.mu_r = 0, p.physics.kn = 1e4;
    test::displacementSteps(p, choice::Method::Heun);
    const Trajectory start = runTo(p, 0.05);
    for (const auto how : {choice::StageContacts::StageBreaks, choice::StageContacts::Stage}) {
      p.integrator.stage_contacts = how;
      const Trajectory other = runTo(p, 0.05);
      if (muS == 0)
        EXPECT_EQ(other.displacement, start.displacement) << choice::name(how);
      else
        EXPECT_GT(largestDifference(other, start), 0) << choice::name(how);
    }
  }
  Params euler = frictionalRate();
  test::displacementSteps(euler, choice::Method::Euler);
  euler.integrator.stage_contacts = choice::StageContacts::Stage;
  EXPECT_THROW(validate(euler, "in.toml"), InputError);
}

TEST(StepControl, TheLastStepsSlipNeedsTheDisplacementRule) {
  Params p = frictionalRate();
  p.integrator.method = choice::Method::Rkc;
  p.integrator.step = choice::StepRule::Error;
  p.integrator.slip_source = choice::SlipSource::LastStep;
  try {
    validate(p, "in.toml");
    FAIL() << "slip_source \"last_step\" with step \"error\" must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("in.toml: integrator.slip_source"), std::string::npos)
        << e.what();
  }
}

TEST(StepControl, TheControllerAcceptsProposesAndRedoesByEachErrorModel) {
  // Tolerance 1e-3. Accepted at error 2.5e-4: the next step may be 0.9·(1e-3/2.5e-4)^½ = 1.8
  // times longer (the O(dt²) estimate's factor), at most 2 (at error 1e-4: 0.9·√10 > 2).
  // Rejected at error 4e-3: redone at 0.9·(1/4)^½ = 0.45 ("smooth") or 0.9/4 = 0.225 ("stiff",
  // an O(dt) error; "cones" where a finite cone's spring set it); never below 0.2 (error 1:
  // 0.9·√1e-3 = 0.028 → 0.2).
  Params::Integrator p;
  p.tolerance = 1e-3;
  p.error_model = choice::ErrorModel::Smooth;
  StepController smooth(p);
  p.error_model = choice::ErrorModel::Stiff;
  StepController stiff(p);
  EXPECT_EQ(smooth.limit(0.3), 0.3) << "no proposal before the first accepted step";
  EXPECT_TRUE(smooth.judge(2.5e-4, 0.1).accepted);
  EXPECT_NEAR(smooth.nextStep(), 0.18, 1e-15);
  EXPECT_NEAR(smooth.limit(0.3), 0.18, 1e-15);
  EXPECT_EQ(smooth.limit(0.1), 0.1) << "the proposal only bounds";
  EXPECT_TRUE(smooth.judge(1e-4, 0.1).accepted);
  EXPECT_NEAR(smooth.nextStep(), 0.2, 1e-15) << "growth at most 2";
  const StepController::Verdict a = smooth.judge(4e-3, 0.1), b = stiff.judge(4e-3, 0.1);
  EXPECT_FALSE(a.accepted);
  EXPECT_FALSE(b.accepted);
  EXPECT_NEAR(a.redoFactor, 0.45, 1e-15);
  EXPECT_NEAR(b.redoFactor, 0.225, 1e-15);
  EXPECT_NEAR(smooth.nextStep(), 0.2, 1e-15) << "a rejection proposes nothing";
  EXPECT_EQ(smooth.judge(1.0, 0.1).redoFactor, StepController::kShrink);
  EXPECT_TRUE(stiff.judge(1e-3, 0.1).accepted) << "the tolerance itself passes";
  EXPECT_NEAR(stiff.nextStep(), 0.09, 1e-15) << "both models propose alike";
  // "cones": O(dt) only when a spring with a finite cone sets the error.
  p.error_model = choice::ErrorModel::Cones;
  StepController cones(p);
  EXPECT_NEAR(cones.judge(4e-3, 0.1, false).redoFactor, 0.45, 1e-15);
  EXPECT_NEAR(cones.judge(4e-3, 0.1, true).redoFactor, 0.225, 1e-15);
  EXPECT_NEAR(stiff.judge(4e-3, 0.1, false).redoFactor, 0.225, 1e-15) << "stiff: always O(dt)";
  // spring_onset = "bounded": a spring starting at slip 0.5 a per unit time halts it within the
  // step, its stretch term about dt·0.5/2, so dt ≤ 2·0.9·1e-3/0.5 = 3.6e-3; no slip, no bound.
  EXPECT_NEAR(smooth.onsetStep(0.5), 3.6e-3, 1e-17);
  EXPECT_TRUE(std::isinf(smooth.onsetStep(0.0)));
}

TEST(StepControl, ATrialStageBeyondTheOverlapAbortIsRedoneNotFatal) {
  // A fresh packing at φ = 0.54 with stiff springs (F0 = 0, {∞,0}, k_n = 1e6) and rkc: the
  // first step tried is disp_max's, whose late stages overlap by ~1.5 a (measured) and once
  // ended the run at step 0. A trial is not the trajectory: the step is redone smaller, and only
  // accepted states meet run.overlap_abort (at the next step's start). Euler with disp_max
  // 1e-3 from the same packing never overlaps that far.
  Params p;
  p.system.N = 100;
  p.system.phi = 0.54;
  p.shear.control = choice::Control::Rate;
  p.physics.F0 = 0;
  p.physics.mu_s = kInfinity;
  p.physics.mu_r = 0;
  p.physics.kn = 1e6;
  p.integrator.method = choice::Method::Rkc;
  p.integrator.step = choice::StepRule::Error;
  p.integrator.disp_max = 0.05;
  p.integrator.tolerance = 3e-3;
  Simulation sim(p, generatePacking(p.system));
  for (int k = 0; k < 5; ++k) {
    const StepInfo info = sim.step();
    ASSERT_LT(info.maxOverlap, p.run.overlap_abort) << "step " << k;
  }
  EXPECT_GT(sim.rejectedSteps(), 0);
  EXPECT_GT(sim.strain(), 0);
}

TEST(StepControl, NeedsTheMidpointScheme) {
  const std::string text = "[integrator]\nmethod = \"euler\"\nstep = \"error\"\n";
  try {
    parseParams(text, "in.toml");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("in.toml"), std::string::npos) << what;
    EXPECT_NE(what.find("integrator.method"), std::string::npos) << what;
  }
  EXPECT_THROW(parseParams("[integrator]\nstep = \"smart\"\n", "in.toml"), InputError);
  try {
    parseParams("[integrator]\nmethod = \"rkc\"\nstep = \"displacement\"\n", "in.toml");
    ADD_FAILURE() << "rkc accepted without step = \"error\"";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("integrator.step = \"error\""), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(
      parseParams("[integrator]\nmethod = \"rkc\"\nstep = \"error\"\nstages = 1\n", "in.toml"),
      InputError);
  EXPECT_TRUE(parseParams("[integrator]\nmethod = \"rkc\"\nstep = \"error\"\nstages = \"auto\"\n",
                          "in.toml")
                  .integrator.autoStages());
  EXPECT_THROW(parseParams("[integrator]\nmethod = \"midpoint\"\nstep = \"error\"\ntolerance = 0\n",
                           "in.toml"),
               InputError);
  const Params ok = parseParams(
      "[integrator]\nmethod = \"midpoint\"\nstep = \"error\"\ntolerance = 1e-4\n", "in.toml");
  EXPECT_TRUE(ok.integrator.errorControlled());
  EXPECT_EQ(ok.integrator.tolerance, 1e-4);
}
