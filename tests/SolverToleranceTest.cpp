// SPDX-License-Identifier: BSD-3-Clause
// The default PCG tolerance against a tight solve of the same state: the stresses a run reports
// and the velocities it moves with must not depend on where the default stops the solve.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "TestSystems.hpp"
#include "sim/Simulation.hpp"

using namespace shearjam;

namespace {
/// A deep copy (a Simulation may reorder its configuration's Views).
Configuration copyOf(const Configuration& c) {
  std::vector<int> same(c.radius.extent(0));
  std::iota(same.begin(), same.end(), 0);
  return permuted(c, same);
}

struct Evaluation {
  double etaR = 0, N1 = 0, N2 = 0, shear = 0, rate = 0;
  std::vector<double> W;
  int iterations = 0;
};

/// One cold-start evaluation of `c` at the solver tolerance `tol`.
Evaluation evaluateAt(Params p, const Configuration& c, double tol) {
  p.solver.tolerance = tol;
  Simulation sim(p, copyOf(c));
  const StepInfo info = sim.evaluate();
  const Sym3 s = info.stress.total();
  Evaluation e;
  e.etaR = sim.relativeViscosity(s, sim.rate());
  e.N1 = s.xx - s.yy, e.N2 = s.yy - s.zz, e.shear = s.xy, e.rate = sim.rate();
  auto W = Kokkos::create_mirror_view_and_copy(HostSpace(), sim.velocities());
  for (std::size_t k = 0; k < W.extent(0); ++k) e.W.push_back(W(k, 0));
  e.iterations = info.cgIterations;
  return e;
}

/// The default's evaluation against a 1e-11 solve. Measured at 1e-6 against 1e-12 (session 31,
/// N = 500 steady states of the reference case and of φ = 0.54 under rate control): η_r within
/// 6e-7 of itself, N1 and N2 within 1e-6 of the shear stress, the velocities within 1.8e-5 of
/// the largest; the bounds below leave 10–15× of that.
void expectTheDefaultMatchesATightSolve(const Params& p, const Configuration& c) {
  const double byDefault = Params{}.solver.tolerance;
  const Evaluation loose = evaluateAt(p, c, byDefault), tight = evaluateAt(p, c, 1e-11);
  ASSERT_GT(tight.iterations, loose.iterations) << "the tight solve must go further";
  EXPECT_NEAR(loose.etaR, tight.etaR, 1e-5 * tight.etaR);
  EXPECT_NEAR(loose.rate, tight.rate, 1e-5 * std::fabs(tight.rate));
  EXPECT_NEAR(loose.N1, tight.N1, 2e-5 * std::fabs(tight.shear));
  EXPECT_NEAR(loose.N2, tight.N2, 2e-5 * std::fabs(tight.shear));
  double largest = 0, off = 0;
  for (std::size_t k = 0; k < tight.W.size(); ++k) {
    largest = std::max(largest, std::fabs(tight.W[k]));
    off = std::max(off, std::fabs(loose.W[k] - tight.W[k]));
  }
  EXPECT_LT(off, 2e-4 * largest) << "velocities at tolerance " << byDefault;
}
}  // namespace

TEST(SolverTolerance, AShearedFrictionalStateUnderImposedStressAsATightSolveGivesIt) {
  // Contacts and near-contacts from 40 steps of shear at φ = 0.52 under σ/σ0 = 10.
  Params p = test::frictionalStressParams(300, 0.52);
  Simulation warmup(p, generatePacking(p.system));
  for (int n = 0; n < 40; ++n) warmup.step();
  ASSERT_GT(largestOverlap(warmup.configuration()), 0) << "a state with contacts";
  expectTheDefaultMatchesATightSolve(p, warmup.configuration());
}

TEST(SolverTolerance, ADenseFrictionlessPackingUnderImposedRateAsATightSolveGivesIt) {
  // φ = 0.58 without friction: the gaps are the narrowest, the lubrication the stiffest.
  Params p;
  p.system.N = 300, p.system.phi = 0.58;
  p.shear.control = choice::Control::Rate;
  p.physics.mu_s = 0;
  expectTheDefaultMatchesATightSolve(p, generatePacking(p.system));
}
