// A tiled state: every particle keeps its neighborhood (the minimum-image separations to all
// particles within a cutoff, Lees–Edwards offset included), and its radius and velocities.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

#include "TestSystems.hpp"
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
  for (int q = 0; q < 6 * N; ++q) s.W.push_back(q), s.parts.push_back(-q), s.parts.push_back(0.5 * q);
  for (int q = 0; q < 3 * N; ++q) s.displacement.push_back(q * q);
  s.needBuild = 0;
  s.offsets.assign(N + 1, 0);

  const SimulationState t = tiled(s, k);
  const int M = k * k * k * N;
  ASSERT_EQ(t.particles(), M);
  EXPECT_EQ(t.needBuild, 1);  // the list is rebuilt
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
      for (int q = 0; q < 6; ++q) {
        EXPECT_EQ(t.W[6 * j + q], s.W[6 * i + q]);
        for (int c = 0; c < 2; ++c)
          EXPECT_EQ(t.parts[c * 6 * M + 6 * j + q], s.parts[c * 6 * N + 6 * i + q]);
      }
      for (int d = 0; d < 3; ++d)
        EXPECT_EQ(t.displacement[d * M + j], s.displacement[d * N + i]);
    }
}
