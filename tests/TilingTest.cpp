// SPDX-License-Identifier: BSD-3-Clause
// A tiled state: every particle keeps its neighborhood (the minimum-image separations to all
// particles within a cutoff, Lees–Edwards offset included), its radius and velocities, and its
// neighbor-list row with the springs, each entry pointing to a partner at the same separation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

#include "TestSystems.hpp"
#include "io/Checkpoint.hpp"
#include "neighbors/NeighborList.hpp"
#include "sim/Simulation.hpp"
#include "sim/Tiling.hpp"

using namespace shearjam;

namespace {
using Separations = std::vector<std::array<double, 3>>;

/// Separations r_i − r_j to every j within rc of i, by brute force, sorted.
Separations neighborhood(const SimulationState& s, int i, double rc) {
  Separations out;
  const Vec3 ri{s.x[3 * i], s.x[3 * i + 1], s.x[3 * i + 2]};
  for (int j = 0; j < s.particles(); ++j) {
    if (j == i) continue;
    const Vec3 d = s.box.separation(ri, Vec3{s.x[3 * j], s.x[3 * j + 1], s.x[3 * j + 2]});
    if (norm(d) < rc) out.push_back({d.x, d.y, d.z});
  }
  std::sort(out.begin(), out.end());
  return out;
}
/// A pair's springs as particle i sees them, from entry m of row i: stored once, on the entry of
/// the smaller index, ξ from that side (ContactHistory::of).
struct Spring {
  double xi[3], psi[3];
  int flags;
};
Spring springSeenFrom(const SimulationState& st, int i, int m) {
  const int j = st.neighbors[m];
  int stored = m;
  for (int n = st.offsets[j]; i > j && n < st.offsets[j + 1]; ++n)
    if (st.neighbors[n] == i) stored = n;
  const double side = i < j ? 1 : -1;
  Spring out{};
  for (int q = 0; q < 3; ++q)
    out.xi[q] = side * st.xi[3 * stored + q], out.psi[q] = st.psi[3 * stored + q];
  out.flags = st.flags[stored];
  return out;
}
}  // namespace

TEST(Tiling, EveryCopyKeepsItsNeighborhoodAndItsVelocities) {
  const int N = 40, k = 2;
  const test::HostSystem sys = test::randomSystem(N, 0.25, 0.37, 5);
  SimulationState s;
  s.box = sys.box;
  ASSERT_GT(s.box.offset, 0);  // a sheared box: the y images are shifted
  auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), sys.x);
  auto a = Kokkos::create_mirror_view_and_copy(HostSpace(), sys.radius);
  for (int i = 0; i < N; ++i) {
    for (int d = 0; d < 3; ++d) s.x.push_back(x(i, d));
    s.radius.push_back(a(i));
  }
  for (int q = 0; q < 6 * N; ++q)
    s.W.push_back(q), s.parts.push_back(-q), s.parts.push_back(0.5 * q);
  for (int q = 0; q < 3 * N; ++q) s.displacement.push_back(q * q);
  for (int q = 0; q < 12 * N; ++q) s.previousSolution.push_back(0.25 * q);
  NeighborList list;
  buildNeighborList(sys.box, sys.x, sys.radius, 0.5, 0.3, list);
  auto offsets = Kokkos::create_mirror_view_and_copy(HostSpace(), list.offsets);
  auto nbr = Kokkos::create_mirror_view_and_copy(HostSpace(), list.neighbors);
  for (int i = 0; i <= N; ++i) s.offsets.push_back(offsets(i));
  for (int m = 0; m < list.pairs; ++m) {
    s.neighbors.push_back(nbr(m)), s.flags.push_back(m % 3);
    for (int q = 0; q < 3; ++q) s.xi.push_back(m + 0.1 * q), s.psi.push_back(-m - 0.1 * q);
  }
  ASSERT_GT(list.pairs, N);  // a list worth tiling
  s.needBuild = 0;

  const SimulationState t = tiled(s, k);
  const int M = k * k * k * N;
  ASSERT_EQ(t.particles(), M);
  EXPECT_EQ(t.needBuild, 0);
  ASSERT_EQ(t.offsets.size(), static_cast<size_t>(M) + 1);
  const auto separation = [](const SimulationState& st, int i, int j) {
    return st.box.separation(Vec3{st.x[3 * i], st.x[3 * i + 1], st.x[3 * i + 2]},
                             Vec3{st.x[3 * j], st.x[3 * j + 1], st.x[3 * j + 2]});
  };
  EXPECT_DOUBLE_EQ(t.box.Lx, k * s.box.Lx);
  EXPECT_DOUBLE_EQ(t.box.Ly, k * s.box.Ly);
  const double rc = 0.45 * std::min({s.box.Lx, s.box.Ly, s.box.Lz});  // unique minimum images
  for (int copy = 0; copy < k * k * k; ++copy)
    for (int i = 0; i < N; ++i) {
      const int j = copy * N + i;
      const Separations want = neighborhood(s, i, rc), got = neighborhood(t, j, rc);
      ASSERT_EQ(got.size(), want.size()) << "copy " << copy << " particle " << i;
      for (size_t m = 0; m < want.size(); ++m)
        for (int d = 0; d < 3; ++d)
          ASSERT_NEAR(got[m][d], want[m][d], 1e-9) << "copy " << copy << " particle " << i;
      EXPECT_EQ(t.radius[j], s.radius[i]);
      ASSERT_EQ(t.offsets[j + 1] - t.offsets[j], s.offsets[i + 1] - s.offsets[i]);
      for (int m = s.offsets[i], m2 = t.offsets[j]; m < s.offsets[i + 1]; ++m, ++m2) {
        EXPECT_EQ(t.neighbors[m2] % N, s.neighbors[m]);
        const Vec3 d = separation(t, j, t.neighbors[m2]) - separation(s, i, s.neighbors[m]);
        EXPECT_LT(norm(d), 1e-9) << "copy " << copy << " entry " << m;
        const Spring original = springSeenFrom(s, i, m), copied = springSeenFrom(t, j, m2);
        EXPECT_EQ(copied.flags, original.flags) << "copy " << copy << " entry " << m;
        for (int q = 0; q < 3; ++q) {
          EXPECT_EQ(copied.xi[q], original.xi[q]) << "copy " << copy << " entry " << m;
          EXPECT_EQ(copied.psi[q], original.psi[q]) << "copy " << copy << " entry " << m;
        }
      }
      for (int q = 0; q < 6; ++q) {
        EXPECT_EQ(t.W[6 * j + q], s.W[6 * i + q]);
        for (int c = 0; c < 2; ++c) {
          EXPECT_EQ(t.parts[c * 6 * M + 6 * j + q], s.parts[c * 6 * N + 6 * i + q]);
          EXPECT_EQ(t.previousSolution[c * 6 * M + 6 * j + q],
                    s.previousSolution[c * 6 * N + 6 * i + q]);
        }
      }
      for (int d = 0; d < 3; ++d) EXPECT_EQ(t.displacement[d * M + j], s.displacement[d * N + i]);
    }
}

// A periodic replica of a sheared frictional suspension under imposed stress steps like the
// original: the same rate, stress and time step (intensive quantities), to solver precision.
TEST(Tiling, ATiledStateStepsLikeTheOriginal) {
  Params p = test::frictionalStressParams(100, 0.45);
  test::displacementSteps(p, choice::Method::Midpoint);
  // Solves far below the 1e-6 compared: the two systems' solves stop at different iterates.
  p.solver.tolerance = 1e-10;
  Simulation original(p, generatePacking(p.system));
  for (int k = 0; k < 40; ++k) original.step();
  const SimulationState t = tiled(original.state(), 2);
  Params pt = p;
  pt.system.N = t.particles();
  Simulation replica(pt, configurationOf(t));
  replica.restore(t);
  int springs = 0;
  for (double v : t.xi) springs += v != 0;
  ASSERT_GT(springs, 80);  // stretched springs are carried
  for (int k = 0; k < 3; ++k) {
    const StepInfo a = original.step(), b = replica.step();
    EXPECT_NEAR(b.rate, a.rate, 1e-6 * std::fabs(a.rate)) << "step " << k;
    EXPECT_NEAR(b.dt, a.dt, 1e-6 * a.dt) << "step " << k;
    EXPECT_NEAR(b.stress.part[kContact].xy, a.stress.part[kContact].xy,
                1e-6 * std::fabs(a.stress.part[kContact].xy))
        << "step " << k;
    EXPECT_NEAR(b.stress.part[kHydro].xy, a.stress.part[kHydro].xy,
                1e-6 * std::fabs(a.stress.part[kHydro].xy))
        << "step " << k;
  }
}
