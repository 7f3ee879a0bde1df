// SPDX-License-Identifier: BSD-3-Clause
// Why an error-controlled step was redone (sim/RedoDiagnosis.hpp): the classifier on two spheres
// whose contact forms, ends or slides inside a step, and on a run: every redo gets one cause,
// the place found is the estimate's own largest term, and observing changes no trajectory.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "TestSystems.hpp"
#include "config/Params.hpp"
#include "sim/Simulation.hpp"

using namespace shearjam;
namespace fs = std::filesystem;

namespace {

/// Two radius-1 spheres along z with surface gap `gap` (negative: overlapping), frictional,
/// no repulsion, evaluated once so that list, springs and geometry are those of a step's start.
struct Pair {
  Params p;
  Simulation sim;
  PairGeometries geom;
  View2<double> U = View2<double>("test::U", 12, 1);

  explicit Pair(double gap, double muS = 1)
      : p(params(muS)), sim(p, test::spheres({Vec3{10, 10, 9}, Vec3{10, 10, 11 + gap}}, 1.0, 20)) {
    sim.evaluate();
    computePairGeometry(sim.box(), sim.configuration().x, sim.configuration().radius,
                        sim.neighborList(), geom);
  }
  static Params params(double muS) {
    Params q;
    q.shear.control = choice::Control::Rate;
    q.physics.F0 = 0;
    q.physics.mu_s = muS;
    q.physics.mu_r = 0;
    q.physics.kn = 1e4;
    return q;
  }
  /// Sets particle i's translation and rotation (the trial's U, measured against U₀ = 0).
  void move(int i, Vec3 u, Vec3 omega = {}) {
    auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), U);
    h(6 * i, 0) = u.x, h(6 * i + 1, 0) = u.y, h(6 * i + 2, 0) = u.z;
    h(6 * i + 3, 0) = omega.x, h(6 * i + 4, 0) = omega.y, h(6 * i + 5, 0) = omega.z;
    Kokkos::deep_copy(U, h);
  }
  RedoDiagnosis diagnosis;
  RedoRecord diagnose(double dt, bool rejected = true) {
    StepTrial t;
    t.list = &sim.neighborList(), t.history = &sim.contacts(), t.law = &sim.contactLaw();
    t.radius = sim.configuration().radius, t.start = sim.box(), t.x0 = sim.configuration().x;
    t.from = sim.contacts().state, t.lastGeom = geom;
    t.U = U, t.dU = U, t.rate = 0, t.rate0 = 0, t.dt = dt, t.largestRadius = 1;
    return diagnosis.diagnose(t, rejected);
  }
};

}  // namespace

TEST(StepControlRedo, APairThatTouchesInsideTheStepIsAnOnset) {
  // Gap 0.01 a closed at 1 a per unit time from each side for 0.01: the end overlaps by 0.01.
  Pair pair(0.01);
  pair.move(0, {0, 0, 1}), pair.move(1, {0, 0, -1});
  const RedoRecord r = pair.diagnose(0.01);
  EXPECT_EQ(r.cause, RedoCause::Onset);
  EXPECT_EQ(r.where, 'x');
  EXPECT_NEAR(r.located, 0.01, 1e-12) << "dt |U − U₀| of either sphere";
  EXPECT_EQ(r.pi, 0);
  EXPECT_EQ(r.pj, 1);
  EXPECT_NEAR(r.h0, 0.01, 1e-12);
  EXPECT_NEAR(r.h1, -0.01, 1e-12);
  EXPECT_EQ(r.onsets, 1);
  EXPECT_EQ(r.releases, 0);
  EXPECT_DOUBLE_EQ(r.closestApproach, r.h1);
  EXPECT_EQ(r.flags0, 0) << "no spring at the start";
  EXPECT_TRUE(r.flags1 & ContactState::kActive) << "a contact at the end";
}

TEST(StepControlRedo, ARedoDatesItsContactByTheAcceptedStepsOnsets) {
  // The same trial first as an accepted step (its onset recorded), then as a redone one: the
  // named contact began one accepted step before.
  Pair pair(0.01);
  pair.move(0, {0, 0, 1});
  pair.move(1, {0, 0, -1});
  EXPECT_EQ(pair.diagnose(0.01).age, 0) << "no accepted step before";
  const RedoRecord accepted = pair.diagnose(0.01, false);
  ASSERT_EQ(accepted.onsetPairs.size(), 1u);
  EXPECT_EQ(accepted.onsetPairs[0], std::make_pair(0, 1));
  EXPECT_EQ(pair.diagnose(0.01).age, 1);
  pair.diagnose(0.01, false);  // a second accepted step with the same onset
  EXPECT_EQ(pair.diagnose(0.01).age, 1) << "the newest onset dates it";
}

TEST(StepControlRedo, APairThatSeparatesInsideTheStepIsARelease) {
  Pair pair(-0.005);
  pair.move(1, {0, 0, 1});
  const RedoRecord r = pair.diagnose(0.01);
  EXPECT_EQ(r.cause, RedoCause::Release);
  EXPECT_NEAR(r.h0, -0.005, 1e-12);
  EXPECT_NEAR(r.h1, 0.005, 1e-12);
  EXPECT_EQ(r.releases, 1);
  EXPECT_EQ(r.onsets, 0);
}

TEST(StepControlRedo, ASpringPushedOntoItsConeIsAConeChange) {
  // Overlap 0.01: F_n = k_n δ = 100, the cone μ_s F_n = 100. Sphere 1 only spins, so its
  // surface slides by a Ω dt = 0.1 a, which stretches k_t ξ to 500: beyond the cone at the end.
  Pair pair(-0.01);
  pair.move(1, {}, {0, 10, 0});
  const RedoRecord r = pair.diagnose(0.01);
  EXPECT_EQ(r.cause, RedoCause::Cone);
  EXPECT_EQ(r.where, 's') << "the sliding slip a Ω dt = 0.1 is the largest term";
  EXPECT_NEAR(r.located, 0.1, 1e-12);
  EXPECT_NEAR(r.coneBounded, 2 * 100 / 5e3, 1e-12) << "the cone's diameter 2 μ F_n / k_t";
  EXPECT_FALSE(r.flags0 & ContactState::kSliding) << "sticking at the start";
  EXPECT_TRUE(r.flags1 & ContactState::kSliding) << "on the cone at the end";
  EXPECT_EQ(r.cones, 1);
}

TEST(StepControlRedo, NoChangeOfContactIsOther) {
  Pair apart(0.5);
  apart.move(0, {0.3, 0, 0});
  const RedoRecord r = apart.diagnose(0.01);
  EXPECT_EQ(r.cause, RedoCause::Other);
  EXPECT_EQ(r.onsets + r.releases + r.cones, 0);
  EXPECT_EQ(r.pi, 0);
  EXPECT_EQ(r.pj, 1);
  EXPECT_NEAR(r.h1, r.h0, 1e-4) << "the named pair is the particle's closest, for the record";
}

namespace {
/// A frictional, stress-controlled N = 80 suspension under the default integrator (rkc "auto",
/// error control at 1e-3, Params' defaults), which redoes steps from the start.
Params redoingRun() {
  return test::frictionalStressParams(80, 0.45);
}

SimulationState runSteps(const Params& p, int steps) {
  Simulation sim(p, generatePacking(p.system));
  for (int k = 0; k < steps; ++k) sim.step();
  return sim.state();
}
}  // namespace

TEST(StepControlRedo, EveryRedoHasOneCauseAndTheLogChangesNothing) {
  const Params p = redoingRun();
  const int steps = 40;
  const SimulationState quiet = runSteps(p, steps);
  ASSERT_GT(quiet.rejectedSteps, 0) << "the test must redo steps";
  ASSERT_EQ(quiet.redoCauses.size(), static_cast<size_t>(kRedoCauses));
  long sum = 0;
  for (long n : quiet.redoCauses) sum += n;
  EXPECT_EQ(sum, quiet.rejectedSteps);

  const fs::path log = fs::temp_directory_path() / "shearjam_redo_log_test.csv";
  fs::remove(log);
  ::setenv("SHEARJAM_REDO_LOG", log.c_str(), 1);
  const SimulationState logged = runSteps(p, steps);
  ::unsetenv("SHEARJAM_REDO_LOG");
  EXPECT_EQ(logged.x, quiet.x) << "observing must not move the trajectory";
  EXPECT_EQ(logged.W, quiet.W);
  EXPECT_EQ(logged.xi, quiet.xi);
  EXPECT_EQ(logged.redoCauses, quiet.redoCauses);

  // One row per redo and per accepted step; each redo's place is the estimate's largest term.
  std::ifstream in(log);
  std::string line;
  std::getline(in, line);
  long accepted = 0, redone = 0, located = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
    ASSERT_EQ(f.size(), 24u) << line;
    if (f[6] == "1") {
      ++accepted;
      continue;
    }
    ++redone;
    if (f[7] == "unusable") continue;
    const double error = std::stod(f[4]), found = std::stod(f[11]);
    EXPECT_NEAR(found, error, 1e-5 * error) << line;
    ++located;
  }
  EXPECT_EQ(accepted, steps);
  EXPECT_EQ(redone, quiet.rejectedSteps);
  EXPECT_GT(located, 0);
  fs::remove(log);
}
