// SPDX-License-Identifier: BSD-3-Clause
// k_n "auto" (sim/StiffnessAdapter): what each window's largest overlap does to the stiffness.
#include <gtest/gtest.h>

#include "sim/StiffnessAdapter.hpp"

using namespace shearjam;

namespace {
/// Target overlap 0.03 a, windows of 0.1 × 0.05 = 0.005 strain, transient to strain 1.
Params autoParams() {
  Params p;
  p.physics.kn = 0;  // "auto"
  p.physics.overlap_target = 0.03;
  p.run.output_strain = 0.05;
  p.run.transient_strain = 1.0;
  return p;
}

/// One window from `strain`: a step inside it with overlap `inside`, one just past its end
/// with `last`; returns the stiffness after the window, starting from kn.
double window(StiffnessAdapter& a, double kn, double strain, double inside, double last) {
  const double mid = a.next(kn, inside, strain + 0.002);
  EXPECT_EQ(mid, kn) << "changed inside the window";
  return a.next(kn, last, strain + 0.006);
}
}  // namespace

TEST(StiffnessAdapter, StiffensByTheWindowsLargestExcessAtMostTwofold) {
  StiffnessAdapter a(autoParams(), 10.0, 0.0);
  // 1.5 × the target inside the window, less at its end: the window's largest counts.
  EXPECT_DOUBLE_EQ(window(a, 1000, 0.0, 0.045, 0.01), 1500);
  EXPECT_DOUBLE_EQ(window(a, 1500, 0.006, 0.2, 0.2), 3000);     // 6.7 × the target: capped at ×2
  EXPECT_DOUBLE_EQ(window(a, 3000, 0.012, 0.02, 0.025), 3000);  // within (0.5, 1] × the target
}

TEST(StiffnessAdapter, SoftensByTenPercentDownToTheFloorOnlyWithContacts) {
  StiffnessAdapter a(autoParams(), 950.0, 0.0);
  EXPECT_DOUBLE_EQ(window(a, 1000, 0.0, 0.01, 0.005), 950);  // ×0.9 = 900, held at the floor
  EXPECT_DOUBLE_EQ(window(a, 2000, 0.006, 0.01, 0.005), 1800);
  EXPECT_DOUBLE_EQ(window(a, 1800, 0.012, 0.0, 0.0), 1800);  // no contacts: no change
  EXPECT_DOUBLE_EQ(window(a, 1800, 0.018, -1e300, -1e300), 1800);
}

TEST(StiffnessAdapter, TransientSofteningStopsAtTheAveragedWindow) {
  Params p = autoParams();
  p.physics.kn_softening = choice::KnSoftening::Transient;
  StiffnessAdapter a(p, 1.0, 0.99);
  EXPECT_DOUBLE_EQ(a.next(1000, 0.005, 0.996), 900);  // a window ending before strain 1: ×0.9
  EXPECT_DOUBLE_EQ(a.next(900, 0.005, 1.002), 900);   // one ending in the averaged window: kept
  EXPECT_DOUBLE_EQ(a.next(900, 0.1, 1.008), 1800);    // stiffening goes on there
}

TEST(StiffnessAdapter, AFixedStiffnessNeverChanges) {
  Params p = autoParams();
  p.physics.kn = 1e4;
  StiffnessAdapter a(p, 1.0, 0.0);
  for (const double overlap : {0.0, 0.001, 0.5}) EXPECT_EQ(a.next(1e4, overlap, 1.0), 1e4);
}

TEST(StiffnessAdapter, ItsWindowResumesFromACheckpoint) {
  StiffnessAdapter a(autoParams(), 1.0, 0.0), b(autoParams(), 1.0, 0.0);
  EXPECT_EQ(a.next(1000, 0.06, 0.002), 1000);  // inside the first window: remembered
  b.setWindow(a.window());
  EXPECT_DOUBLE_EQ(a.next(1000, 0.0, 0.006), 2000);
  EXPECT_DOUBLE_EQ(b.next(1000, 0.0, 0.006), 2000);
}
