// SPDX-License-Identifier: BSD-3-Clause
// LF_DEM's binary configurations (io/LfdemBinaryFile.hpp): the layout read field by field into
// our frame, the springs carried into the first neighbor list, and files that do not fit refused
// with the file named. (Its agreement with LF_DEM's own numbers: LfdemReferenceTest.)
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "Shell.hpp"
#include "io/LfdemFile.hpp"
#include "sim/Simulation.hpp"

using namespace shearjam;
namespace fs = std::filesystem;

namespace {
/// The bytes of a format-2 file, little-endian as LF_DEM writes them on this machine.
struct Writer {
  std::string bytes;
  template <class T>
  Writer& put(T v) {
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
    return *this;
  }
  std::string save(const std::string& name) const {
    const std::string path = (test::scratchDir("lfdem_binary") / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
};

/// Three spheres in a 10 × 11 × 12 box (LF_DEM's x, vorticity y, gradient z), shifted by 2.5 along
/// x, and one contact (0, 2) with sliding and rolling stretches.
Writer threeSpheres(std::int32_t format = 2, std::uint32_t p0 = 0, std::uint32_t p1 = 2) {
  Writer w;
  w.put<std::int32_t>(-1).put<std::int32_t>(format).put<std::int32_t>(3);
  for (double v : {0.3, 10.0, 11.0, 12.0, 2.5, 0.0}) w.put(v);
  const double particles[3][4] = {{1, 2, 3, 1}, {4, 5, 6, 1.4}, {1, 2, 4.9, 1}};
  for (const auto& p : particles)
    for (double v : p) w.put(v);
  w.put<std::uint32_t>(1).put(p0).put(p1);
  for (double v : {1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3}) w.put(v);
  return w;
}
}  // namespace

TEST(LfdemBinaryFile, MapsTheBoxParticlesAndSpringsIntoOurFrame) {
  // Ours is (x, y gradient, z vorticity): positions and ξ swap y and z; ψ also turns its sign
  // (LF_DEM's rolling velocity 2 a_red (ω1 − ω0) × n is −P times ours, Ω being pseudovectors).
  const Configuration c = readLfDemConfiguration(threeSpheres().save("three.dat"));
  EXPECT_EQ(c.box.Lx, 10);
  EXPECT_EQ(c.box.Ly, 12);
  EXPECT_EQ(c.box.Lz, 11);
  EXPECT_EQ(c.box.offset, 2.5);
  EXPECT_DOUBLE_EQ(c.strain, 2.5 / 12);
  auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), c.x);
  auto a = Kokkos::create_mirror_view_and_copy(HostSpace(), c.radius);
  EXPECT_EQ(x(1, 0), 4);
  EXPECT_EQ(x(1, 1), 6);
  EXPECT_EQ(x(1, 2), 5);
  EXPECT_EQ(a(1), 1.4);
  ASSERT_EQ(c.springs.size(), 1u);
  const ContactSeed& s = c.springs[0];
  EXPECT_EQ(s.i, 0);
  EXPECT_EQ(s.j, 2);
  EXPECT_EQ(s.xi.x, 1e-3);
  EXPECT_EQ(s.xi.y, 3e-3);
  EXPECT_EQ(s.xi.z, 2e-3);
  EXPECT_EQ(s.psi.x, -4e-3);
  EXPECT_EQ(s.psi.y, -6e-3);
  EXPECT_EQ(s.psi.z, -5e-3);
}

TEST(LfdemBinaryFile, RefusesWhatDoesNotFitNamingTheFile) {
  const auto refused = [](const std::string& path, const std::string& why) {
    try {
      readLfDemConfiguration(path);
      ADD_FAILURE() << path << " was read";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path), std::string::npos) << m;
      EXPECT_NE(m.find(why), std::string::npos) << m;
    }
  };
  Writer cut = threeSpheres();
  cut.bytes.pop_back();
  refused(cut.save("cut.dat"), "contacts take");
  Writer longer = threeSpheres();
  longer.put<double>(0);
  refused(longer.save("longer.dat"), "contacts take");
  refused(threeSpheres(1).save("format1.dat"), "format 1");
  refused(threeSpheres(2, 2, 0).save("order.dat"), "p0 < p1");
  refused(threeSpheres(2, 0, 3).save("range.dat"), "p0 < p1 < 3");
  Writer header;
  header.put<std::int32_t>(-1).put<std::int32_t>(2).put<std::int32_t>(1000);
  refused(header.save("count.dat"), "np = 1000");
}

TEST(LfdemBinaryFile, TheSpringsReachTheFirstContacts) {
  // Two touching spheres, overlap 0.01 a along x, with a seeded sliding stretch in their tangent
  // plane: the first evaluation's contact holds it (μ_s = ∞: no cap), and a seed on a pair that
  // does not touch is dropped like any separated pair's history.
  Params p;
  p.system.N = 2;
  p.shear.control = choice::Control::Rate;
  p.physics.F0 = 0;
  p.physics.mu_s = kInfinity;
  p.physics.kn = 1e4;
  Configuration c = allocateConfiguration(3);
  c.box = Box{12, 12, 12, 0};
  auto x = Kokkos::create_mirror_view(c.x);
  auto a = Kokkos::create_mirror_view(c.radius);
  const double at[3][3] = {{4, 5, 5}, {5.99, 5, 5}, {9, 9, 9}};
  for (int i = 0; i < 3; ++i) {
    for (int d = 0; d < 3; ++d) x(i, d) = at[i][d];
    a(i) = 1;
  }
  Kokkos::deep_copy(c.x, x);
  Kokkos::deep_copy(c.radius, a);
  c.springs = {ContactSeed{0, 1, Vec3{0, 2e-3, -1e-3}, Vec3{}},
               ContactSeed{1, 2, Vec3{0, 1e-3, 0}, Vec3{}}};
  p.system.N = 3;
  Simulation sim(p, c);
  sim.evaluate();
  auto state = Kokkos::create_mirror_view_and_copy(HostSpace(), sim.contacts().state);
  int active = 0;
  for (std::size_t k = 0; k < state.extent(0); ++k) {
    if (!(state(k).flags & ContactState::kActive)) continue;
    ++active;
    EXPECT_EQ(state(k).xi.x, 0);
    EXPECT_DOUBLE_EQ(state(k).xi.y, 2e-3);
    EXPECT_DOUBLE_EQ(state(k).xi.z, -1e-3);
  }
  EXPECT_EQ(active, 1) << "one touching pair; the other seed's pair is apart";
}
