// SPDX-License-Identifier: BSD-3-Clause
// Imposed shear stress: exact stress balance per step, agreement with rate control, relaxation of
// the rate-independent part, shear-jamming bookkeeping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "Shell.hpp"
#include "TestSystems.hpp"
#include "run/Run.hpp"
#include "run/Summary.hpp"
#include "sim/Simulation.hpp"

using namespace shearjam;
namespace fs = std::filesystem;
using test::slurp;

namespace {
Params stressParams(int N, double phi, double sigma) {
  Params p;
  p.system.N = N;
  p.system.phi = phi;
  p.shear.control = choice::Control::Stress;
  p.shear.stress = sigma;
  p.physics.F0 = 1;
  return p;
}
/// A number field of summary.json.
double jsonNumber(const std::string& text, const std::string& key) {
  const auto at = text.find("\"" + key + "\": ");
  EXPECT_NE(at, std::string::npos) << key;
  return std::stod(text.substr(at + key.size() + 4));
}
}  // namespace

namespace {
/// The system of a simulation's last evaluation rebuilt with the kernels alone from its state
/// (positions, neighbor list, springs, γ̇, velocities W): an independent check of the
/// velocities it moves with and of the stress it reports.
struct Rebuilt {
  const Simulation& sim;
  int N;
  ResistanceOperator op;
  PairGeometries geom;
  PairForceModel model;

  Rebuilt(const Simulation& s, const Params& p)
      : sim(s), N(static_cast<int>(s.configuration().radius.extent(0))) {
    const Configuration& c = sim.configuration();
    op.radius = c.radius;
    op.sixPiEta = 1;  // the simulation's internal unit
    op.list = sim.neighborList();
    computePairGeometry(c.box, c.x, c.radius, op.list, geom);
    op.update(geom, p.physics.lub_cutoff, p.physics.lub_regularization);
    model.repulsion.F0 = p.physics.F0, model.repulsion.debyeLength = p.physics.debye_length;
    model.repulsion.xiMax = p.physics.lub_cutoff, model.contact = sim.contactLaw();
  }

  /// |R W − b| / |b|, b = R_FE:E∞ at γ̇ + F_R + F_C.
  double velocityResidual() const {
    View2<double> b("b", 6 * N, 1), RW("RW", 6 * N, 1);
    op.affineForcing(geom, sim.rate(), b, 0);
    addPairForces(model, op.radius, op.list, geom, sim.contacts(), b, 0, false);
    op.apply(sim.velocities(), RW);
    auto hb = Kokkos::create_mirror_view_and_copy(HostSpace(), b);
    auto hr = Kokkos::create_mirror_view_and_copy(HostSpace(), RW);
    double num = 0, den = 0;
    for (int r = 0; r < 6 * N; ++r)
      num += (hr(r, 0) - hb(r, 0)) * (hr(r, 0) - hb(r, 0)), den += hb(r, 0) * hb(r, 0);
    return std::sqrt(num / den);
  }

  /// The stress of W at γ̇ from one pass over the pairs (the run's units).
  StressReport stress() const {
    View2<double> scratch("scratch", 6 * N, 1);
    const PairVirials pairs =
        addPairForces(model, op.radius, op.list, geom, sim.contacts(), scratch, 0, true);
    HydroStressSum sum;
    sum.radius = op.radius, sum.list = op.list, sum.geom = geom, sum.lub = op.pairs;
    sum.W = sim.velocities(), sum.rate = sim.rate(), sum.sixPiEta = op.sixPiEta;
    return sim.report(computeStress(sum, &pairs));
  }
};
}  // namespace

TEST(StressControl, EveryStepHoldsTheImposedStress) {
  // Frictional with repulsion, both integrators: σ_xy (solvent + particles) = σ after combining.
  // The reported stress is γ̇ σ_A + σ_B by linearity; the stress of the velocities, from a pass
  // of their own (Rebuilt), must hold σ too, and equal the reported one part by part.
  for (const choice::Method method : {choice::Method::Euler, choice::Method::Midpoint}) {
    Params p = stressParams(100, 0.45, 10);
    p.physics.mu_s = 1;
    p.physics.mu_r = 0.5;
    test::displacementSteps(p, method);
    Simulation sim(p, generatePacking(p.system));
    for (int n = 0; n < 60; ++n) {
      const StepInfo s = sim.step();
      ASSERT_GT(s.rate, 0) << "flowing forward at σ = 10";
      ASSERT_NEAR(sim.shearStress(s.stress.total(), s.rate), 10.0, 1e-9)
          << choice::name(method) << n;
      if (n % 10 != 9) continue;
      const StepInfo e = sim.evaluate();  // at the step's end, where the state is rebuilt
      const StressReport own = Rebuilt(sim, p).stress();
      EXPECT_NEAR(sim.shearStress(own.total(), e.rate), 10.0, 1e-9) << choice::name(method) << n;
      for (int part = 0; part < kStressParts; ++part) {
        const Sym3 &reported = e.stress.part[part], &passed = own.part[part];
        const double tol = 1e-9 * (1 + std::fabs(passed.xy));
        EXPECT_NEAR(reported.xx, passed.xx, tol) << choice::name(method) << n;
        EXPECT_NEAR(reported.yy, passed.yy, tol) << choice::name(method) << n;
        EXPECT_NEAR(reported.xy, passed.xy, tol) << choice::name(method) << n;
        EXPECT_NEAR(reported.yz, passed.yz, tol) << choice::name(method) << n;
      }
    }
    EXPECT_GT(sim.strain(), 0);
  }
}

TEST(StressControl, VelocitiesMeetTheToleranceOfTheCombinedSystem) {
  // The two columns share solver.tolerance of R W = γ̇ b_A + b_B; the rebuilt residual of W
  // must meet it, and the reported residual must bound it.
  for (double tolerance : {1e-8, 1e-6}) {
    Params p = stressParams(100, 0.45, 10);
    p.physics.mu_s = 1;
    p.solver.tolerance = tolerance;
    Simulation sim(p, generatePacking(p.system));
    // The first evaluation starts from the solvent's rate, far above the suspension's: the
    // shares taken from it break the bound at the rate found, so the solve must go on.
    PhaseTimes times;
    sim.timePhases(&times);
    const StepInfo first = sim.evaluate();
    sim.timePhases(nullptr);
    EXPECT_GE(times.resolves, 1) << "the first solve continued for the rate it found";
    EXPECT_LT(Rebuilt(sim, p).velocityResidual(), tolerance) << "first evaluation";
    EXPECT_LE(Rebuilt(sim, p).velocityResidual(), first.cgResidual * (1 + 1e-6) + 1e-14);
    for (int n = 0; n < 40; ++n) sim.step();
    for (int n = 0; n < 5; ++n) {
      sim.step();
      const StepInfo s = sim.evaluate();
      const double actual = Rebuilt(sim, p).velocityResidual();
      EXPECT_LT(actual, tolerance) << n;
      EXPECT_LE(actual, s.cgResidual * (1 + 1e-6) + 1e-14) << n << ": the reported bound";
      EXPECT_GT(actual, 1e-4 * tolerance) << n << ": solved to the tolerance, not far beyond";
    }
  }
}

TEST(StressControl, RateIndependentPartAloneRelaxesToZeroShearStress) {
  // σ = 0: only repulsion drives the particles (and the box, which may shear back). As the
  // packing relaxes, the repulsive shear stress σ_B,xy (and with it γ̇ = −σ_B/σ_A) decays.
  Params p = stressParams(50, 0.4, 0);
  p.physics.mu_s = 0;
  p.physics.debye_length = 0.05;
  // Euler: the identity below holds for one evaluation's stress and rate (rkc interpolates the
  // stress between its stages, and its rate is their combination).
  test::displacementSteps(p);
  Simulation sim(p, generatePacking(p.system));
  const StepInfo first = sim.evaluate();
  ASSERT_GT(std::fabs(first.rateIndependentStress), 1e-4) << "a random packing is not relaxed";
  // Exponential repulsion relaxes ever more slowly (the gaps open): after 6000 steps σ_B has
  // fallen by more than two orders of magnitude over the whole last 1000 steps.
  double lateStress = 0;
  for (int n = 0; n < 6000; ++n) {
    const StepInfo s = sim.step();
    ASSERT_NEAR(sim.shearStress(s.stress.total(), s.rate), 0.0, 1e-12);
    if (n >= 5000) lateStress = std::max(lateStress, std::fabs(s.rateIndependentStress));
  }
  EXPECT_LT(lateStress, 1e-2 * std::fabs(first.rateIndependentStress));
}

TEST(StressControl, ReproducesTheRateOfARateControlledRun) {
  // Frictionless with repulsion: run at γ̇ = γ̇0, measure σ; impose that σ, measure ⟨γ̇⟩.
  const fs::path base = test::scratchDir("stress_vs_rate");
  Params p = stressParams(80, 0.35, 1);
  p.physics.mu_s = 0;
  p.run.strain = 1.5;
  p.run.transient_strain = 0.3;
  p.run.output_strain = 0.02;
  test::displacementSteps(p);
  p.integrator.disp_max = 2e-3;
  Params rate = p;
  rate.shear.control = choice::Control::Rate;
  rate.shear.rate = 1;
  runSimulation(rate, (base / "rate").string());
  const std::string r = slurp(base / "rate" / "summary.json");
  const double sigma = jsonNumber(r, "shear_stress");
  const double relSigma = jsonNumber(r, "eta_r_err") / jsonNumber(r, "eta_r");
  EXPECT_NEAR(jsonNumber(r, "shear_rate"), 1.0, 1e-12);
  p.shear.stress = sigma;
  runSimulation(p, (base / "stress").string());
  const std::string s = slurp(base / "stress" / "summary.json");
  const double gamma = jsonNumber(s, "shear_rate");
  const double relRate = jsonNumber(s, "shear_rate_err") / gamma;
  // Within three combined standard errors of both runs.
  EXPECT_NEAR(gamma, 1.0, 3 * std::hypot(relSigma, relRate)) << "sigma = " << sigma;
  EXPECT_GT(relRate, 0);
  EXPECT_NEAR(jsonNumber(s, "shear_stress"), sigma, 1e-9 * sigma);
}

TEST(StressControl, StopsAsShearJammedBeyondTheJammingViscosity) {
  // With η_jam = 1.5 any suspension at φ = 0.45 counts as jammed: the run ends after one
  // interval, by time, and says so.
  const fs::path dir = test::scratchDir("jammed");
  Params p = stressParams(80, 0.45, 1);
  p.shear.jam_viscosity = 1.5;
  p.run.strain = 1;
  p.run.transient_strain = 0;
  p.run.output_strain = 0.05;
  const RunSummary r = runSimulation(p, dir.string());
  EXPECT_TRUE(r.jammed);
  EXPECT_LT(r.eta_r, 1e9);
  EXPECT_GT(r.eta_r, 1.5);
  EXPECT_LT(r.strainAveraged, 0.05);
  const std::string summary = slurp(dir / "summary.json");
  EXPECT_NE(summary.find("\"jammed\": true"), std::string::npos);
  for (const char* bad : {": inf", ": -inf", ": nan", ": -nan"})
    EXPECT_EQ(summary.find(bad), std::string::npos) << bad;
}

TEST(StressControl, ASummaryWritesNonFiniteNumbersAsNull) {
  // A shear-jammed run's drift can be infinite (its rate has no spread): JSON has no inf or NaN,
  // and Python's json refused the summary of the first shear-jammed validation point (session
  // 35, docs/validation/f2a_rolling_lfdem), so they are written as null.
  RunSummary r;
  r.jammed = true;
  r.drift = std::numeric_limits<double>::infinity();
  r.eta_r_err = std::numeric_limits<double>::quiet_NaN();
  r.eta_r = 67624.1;
  const std::string json = summaryJson(Params{}, r, 2);
  EXPECT_NE(json.find("\"drift_sigmas\": null,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"eta_r_err\": null,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"eta_r\": 67624.1,"), std::string::npos) << json;
  for (const char* bad : {": inf", ": -inf", ": nan", ": -nan"})
    EXPECT_EQ(json.find(bad), std::string::npos) << bad;
}

TEST(StressControl, RateControlledRunAlsoStopsBeyondTheJammingViscosity) {
  // Under imposed rate the first row with η_r > η_jam ends the run as jammed.
  const fs::path dir = test::scratchDir("jammed_rate");
  Params p = stressParams(80, 0.45, 1);
  p.shear.control = choice::Control::Rate;
  p.shear.jam_viscosity = 1.5;
  p.run.strain = 1;
  p.run.transient_strain = 0;
  p.run.output_strain = 0.02;
  const RunSummary r = runSimulation(p, dir.string());
  EXPECT_TRUE(r.jammed);
  EXPECT_GT(r.eta_r, 1.5);
  // The first row ends with the step that passes strain 0.02 (a step is at most one row long);
  // a second row would end at 0.04 or beyond.
  EXPECT_GE(r.strain, 0.02);
  EXPECT_LT(r.strain, 0.04) << "stopped after the first row";
  EXPECT_NE(slurp(dir / "summary.json").find("\"jammed\": true"), std::string::npos);
}
