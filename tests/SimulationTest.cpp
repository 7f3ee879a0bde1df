// SPDX-License-Identifier: BSD-3-Clause
// The engine end to end: single sphere in shear, translation invariance, determinism, packings.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "Shell.hpp"
#include "TestSystems.hpp"
#include "io/LfdemFile.hpp"
#include "run/Run.hpp"
#include "sim/Simulation.hpp"

using namespace shearjam;
namespace fs = std::filesystem;
using test::slurp;

namespace {
constexpr double kPi = 3.14159265358979323846;

Params rateParams() {
  Params p;
  p.shear.control = choice::Control::Rate;
  p.physics.mu_s = 0;
  p.physics.F0 = 1;
  return p;
}
}  // namespace

TEST(Simulation, SingleSphereFollowsTheShearWithEinsteinStress) {
  const double a = 1.4, L = 20;
  Simulation sim(rateParams(), test::spheres({Vec3{5, 7, 3}}, a, L));
  const StepInfo info = sim.evaluate();
  auto W = Kokkos::create_mirror_view_and_copy(HostSpace(), sim.velocities());
  for (int q = 0; q < 6; ++q) EXPECT_EQ(W(q, 0), 0.0) << "U = U∞, Ω = Ω∞";
  // Only the rigid sphere's own stresslet (20/3)πη a³E∞: η_r = 1 + (5/2)φ exactly.
  const double phi = 4.0 / 3 * kPi * a * a * a / (L * L * L);
  EXPECT_NEAR(sim.relativeViscosity(info.stress.total(), sim.rate()), 1 + 2.5 * phi, 1e-14);
  EXPECT_EQ(info.stress.part[kRepulsion].xy, 0.0);
  EXPECT_EQ(info.stress.part[kContact].xy, 0.0);
  // It moves with u∞ = γ̇ y e_x.
  const StepInfo s = sim.step();
  auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), sim.configuration().x);
  EXPECT_NEAR(x(0, 0), 5 + 7 * s.dt, 1e-12);
  EXPECT_NEAR(x(0, 1), 7, 1e-15);
}

namespace {
Configuration randomPacking(int N, double phi, unsigned seed) {
  Params::System s;
  s.N = N;
  s.phi = phi;
  s.seed = seed;
  return generatePacking(s);
}
Configuration translated(const Configuration& c, const Vec3& shift) {
  Configuration t = c;
  t.x = Positions("translated", c.x.extent(0));
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), c.x);
  for (std::size_t i = 0; i < h.extent(0); ++i) {
    const Vec3 r = c.box.wrap(Vec3{h(i, 0) + shift.x, h(i, 1) + shift.y, h(i, 2) + shift.z});
    h(i, 0) = r.x, h(i, 1) = r.y, h(i, 2) = r.z;
  }
  Kokkos::deep_copy(t.x, h);
  return t;
}
}  // namespace

TEST(Simulation, InvariantUnderGlobalTranslationAcrossTheShearedBoundary) {
  // Random spheres in a box sheared to strain 0.73: pairs across y see the offset.
  const test::HostSystem s = test::randomSystem(150, 0.3, 0.73, 3, 0.002);
  Configuration c;
  c.box = s.box, c.x = s.x, c.radius = s.radius;
  Params p = rateParams();
  p.solver.tolerance = 1e-12;
  Simulation a(p, c), b(p, translated(c, Vec3{2.1, 5.3, -1.7}));
  const StepInfo sa = a.evaluate(), sb = b.evaluate();
  const Sym3 ta = sa.stress.total(), tb = sb.stress.total();
  EXPECT_NEAR(ta.xy, tb.xy, 1e-8 * std::fabs(ta.xy));
  EXPECT_NEAR(ta.xx, tb.xx, 1e-8 * std::fabs(ta.xx));
  EXPECT_NEAR(ta.yy - ta.zz, tb.yy - tb.zz, 1e-8 * std::fabs(ta.yy));
  auto wa = Kokkos::create_mirror_view_and_copy(HostSpace(), a.velocities());
  auto wb = Kokkos::create_mirror_view_and_copy(HostSpace(), b.velocities());
  for (std::size_t k = 0; k < wa.extent(0); ++k) ASSERT_NEAR(wa(k, 0), wb(k, 0), 1e-8) << k;
  EXPECT_GT(sa.cgIterations, 0) << "pairs in lubrication range, across the boundary too";
}

TEST(Simulation, SameSeedSameThreadsSameSummary) {
  Params p = rateParams();
  p.system.N = 120;
  p.system.phi = 0.45;
  p.run.strain = 0.06;
  p.run.transient_strain = 0.02;
  p.run.output_strain = 0.01;
  const fs::path base = test::scratchDir("determinism");
  runSimulation(p, (base / "a").string());
  runSimulation(p, (base / "b").string());
  auto strip = [](std::string s) {  // wall time differs, of course
    const auto i = s.find("\"wall_seconds\"");
    return s.erase(i, s.find('\n', i) - i);
  };
  EXPECT_EQ(strip(slurp(base / "a" / "summary.json")), strip(slurp(base / "b" / "summary.json")));
  EXPECT_EQ(slurp(base / "a" / "series.csv"), slurp(base / "b" / "series.csv"));
  EXPECT_NE(slurp(base / "a" / "series.csv").find("\n0.06"), std::string::npos);
}

TEST(Configuration, PackingIsSeededDenseAndNonOverlapping) {
  const Configuration c = randomPacking(500, 0.58, 9);
  EXPECT_LT(largestOverlap(c), 2e-4);
  auto a = Kokkos::create_mirror_view_and_copy(HostSpace(), c.radius);
  double solid = 0;
  int small = 0;
  for (int i = 0; i < 500; ++i) solid += 4.0 / 3 * kPi * std::pow(a(i), 3), small += a(i) == 1.0;
  EXPECT_NEAR(solid / c.box.volume(), 0.58, 1e-12);
  EXPECT_EQ(small, 366);  // n_s/N = 1.4³/(1.4³ + 1) for equal volume shares
  const Configuration again = randomPacking(500, 0.58, 9);
  auto x1 = Kokkos::create_mirror_view_and_copy(HostSpace(), c.x);
  auto x2 = Kokkos::create_mirror_view_and_copy(HostSpace(), again.x);
  for (int i = 0; i < 500; ++i) ASSERT_EQ(x1(i, 1), x2(i, 1));
}

TEST(Configuration, SortedByCellIsAPermutationInCellOrderXFastest) {
  // A packing in reverse order (generated packings come sorted already).
  const Configuration g = randomPacking(300, 0.4, 5);
  std::vector<int> reversed(300);
  for (int i = 0; i < 300; ++i) reversed[i] = 299 - i;
  Configuration c = permuted(g, reversed);
  c.box.shear(0.2);
  const double width = 2.8;
  const Configuration s = sortedByCell(c, width);
  EXPECT_EQ(s.box.Lx, c.box.Lx);
  EXPECT_EQ(s.box.offset, c.box.offset);
  const auto x0 = Kokkos::create_mirror_view_and_copy(HostSpace(), c.x);
  const auto a0 = Kokkos::create_mirror_view_and_copy(HostSpace(), c.radius);
  const auto x1 = Kokkos::create_mirror_view_and_copy(HostSpace(), s.x);
  const auto a1 = Kokkos::create_mirror_view_and_copy(HostSpace(), s.radius);
  // The same particles: each (x, y, z, a) once, compared as sorted tuples.
  auto tuples = [](const auto& x, const auto& a) {
    std::vector<std::array<double, 4>> t(a.extent(0));
    for (size_t i = 0; i < t.size(); ++i) t[i] = {x(i, 0), x(i, 1), x(i, 2), a(i)};
    std::sort(t.begin(), t.end());
    return t;
  };
  ASSERT_EQ(tuples(x0, a0), tuples(x1, a1));
  // Cell keys (z slowest, x fastest) never decrease along the new order.
  const int n[3] = {static_cast<int>(c.box.Lx / width), static_cast<int>(c.box.Ly / width),
                    static_cast<int>(c.box.Lz / width)};
  const double L[3] = {c.box.Lx, c.box.Ly, c.box.Lz};
  long last = -1;
  for (int i = 0; i < 300; ++i) {
    int cell[3];
    for (int d = 0; d < 3; ++d)
      cell[d] = std::min(n[d] - 1, static_cast<int>(x1(i, d) / L[d] * n[d]));
    const long key = (static_cast<long>(cell[2]) * n[1] + cell[1]) * n[0] + cell[0];
    ASSERT_GE(key, last) << "particle " << i;
    last = key;
  }
}

TEST(Configuration, LfDemTextRoundTripMapsGradientAxis) {
  Configuration c = randomPacking(60, 0.3, 4);
  c.box = Box{c.box.Lx, c.box.Ly * 1.0, c.box.Lz, 0};
  c.box.shear(0.37);
  const std::string path = (test::scratchDir("conf") / "conf.dat").string();
  writeLfDemConfiguration(path, c);
  std::ifstream in(path);
  std::string header, values;
  std::getline(in, header);
  EXPECT_EQ(header, "# np1 np2 vf lx ly lz vf1 vf2 dispx dispy");
  // LF_DEM's reader pairs the fields after the first token of each line: "# " on both.
  std::getline(in, values);
  EXPECT_EQ(values.rfind("# ", 0), 0u) << values;
  const auto count = [](const std::string& line) {
    std::istringstream t(line);
    int n = 0;
    for (std::string w; t >> w;) ++n;
    return n;
  };
  EXPECT_EQ(count(values), count(header));
  const Configuration r = readLfDemConfiguration(path);
  EXPECT_DOUBLE_EQ(r.box.Ly, c.box.Ly);
  EXPECT_NEAR(r.box.offset, c.box.offset, 1e-12);
  auto x1 = Kokkos::create_mirror_view_and_copy(HostSpace(), c.x);
  auto x2 = Kokkos::create_mirror_view_and_copy(HostSpace(), r.x);
  for (int i = 0; i < 60; ++i)
    for (int d = 0; d < 3; ++d) ASSERT_NEAR(x1(i, d), x2(i, d), 1e-12);
}

namespace {
/// An LF_DEM file with the given header and values lines and three particles (LF_DEM axes).
std::string lfDemFile(const fs::path& dir, const std::string& name, const std::string& header,
                      const std::string& values) {
  const std::string path = (dir / name).string();
  std::ofstream(path) << header << '\n' << values << '\n' << "1 2 3 1\n4 5 13 1\n9.5 11 0.5 1.4\n";
  return path;
}
}  // namespace

TEST(Configuration, ReadsTheFilesLfDemWrites) {
  // LF_DEM's generator: 10 fields, values after '#'; its newer one: 9 fields ("disp"); and the
  // values line without '#'.
  const fs::path dir = test::scratchDir("lfdem_read");
  const std::string files[4] = {
      lfDemFile(dir, "ten.dat", "# np1 np2 vf lx ly lz vf1 vf2 dispx dispy",
                "# 2 1 0.012 10 12 14 0.006 0.006 3.5 0"),
      lfDemFile(dir, "nine.dat", "# np1 np2 vf lx ly lz vf1 vf2 disp",
                "# 2 1 0.012 10 12 14 0.006 0.006 3.5"),
      lfDemFile(dir, "bare.dat", "# np1 np2 vf lx ly lz vf1 vf2 dispx dispy",
                "2 1 0.012 10 12 14 0.006 0.006 3.5 0"),
      lfDemFile(dir, "nine-bare.dat", "#np1 np2 vf lx ly lz vf1 vf2 disp",
                "2 1 0.012 10 12 14 0.006 0.006 3.5")};
  for (const std::string& path : files) {
    const Configuration c = readLfDemConfiguration(path);
    ASSERT_EQ(c.radius.extent(0), 3u) << path;
    // LF_DEM (x flow, y vorticity, z gradient) → ours (x, y gradient, z vorticity).
    EXPECT_EQ(c.box.Lx, 10) << path;
    EXPECT_EQ(c.box.Ly, 14) << path;
    EXPECT_EQ(c.box.Lz, 12) << path;
    EXPECT_DOUBLE_EQ(c.box.offset, 3.5) << path;
    EXPECT_DOUBLE_EQ(c.strain, 3.5 / 14) << path;
    auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), c.x);
    auto a = Kokkos::create_mirror_view_and_copy(HostSpace(), c.radius);
    EXPECT_EQ(x(0, 0), 1);
    EXPECT_EQ(x(0, 1), 3);
    EXPECT_EQ(x(0, 2), 2);
    EXPECT_EQ(x(1, 1), 13);
    EXPECT_EQ(a(2), 1.4) << path;
  }
}

TEST(Configuration, MalformedLfDemFilesAreRefusedWithTheReason) {
  const auto error = [](const std::string& path) {
    try {
      readLfDemConfiguration(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const fs::path dir = test::scratchDir("lfdem_malformed");
  const std::string ten = "# np1 np2 vf lx ly lz vf1 vf2 dispx dispy";
  std::string e = error(lfDemFile(dir, "short.dat", ten, "# 2 1 0.012 10 12 14 0.006 0.006 3.5"));
  EXPECT_NE(e.find("short.dat:2: 9 values for the 10 header fields"), std::string::npos) << e;
  e = error(lfDemFile(dir, "word.dat", ten, "# 2 1 0.012 10 12 fourteen 0.006 0.006 3.5 0"));
  EXPECT_NE(e.find("word.dat:2: lz = 'fourteen' is not a number"), std::string::npos) << e;
  e = error(lfDemFile(dir, "header.dat", "np1 np2 vf lx ly lz", "2 1 0.012 10 12 14"));
  EXPECT_NE(e.find("header.dat: not an LF_DEM configuration"), std::string::npos) << e;
  e = error(lfDemFile(dir, "flat.dat", ten, "# 2 1 0.012 10 0 14 0.006 0.006 0 0"));
  EXPECT_NE(e.find("flat.dat:2: lx, ly, lz"), std::string::npos) << e;
  e = error(lfDemFile(dir, "many.dat", ten, "# 3 1 0.012 10 12 14 0.006 0.006 0 0"));
  EXPECT_NE(e.find("many.dat: particle 4 of 4: expected 'x y z radius'"), std::string::npos) << e;
}

TEST(Simulation, RefusesABoxNarrowerThanTheInteractionRange) {
  EXPECT_THROW(Simulation(rateParams(), test::spheres({Vec3{1, 1, 1}}, 1.0, 5.0)), InputError);
}

namespace {
/// Checks every active contact of a run: stretches on the tangent plane, inside the cones.
int checkContacts(Simulation& sim) {
  const NeighborList& list = sim.neighborList();
  PairGeometries geom;
  computePairGeometry(sim.box(), sim.configuration().x, sim.configuration().radius, list, geom);
  auto g = Kokkos::create_mirror_view_and_copy(HostSpace(), geom);
  auto st = Kokkos::create_mirror_view_and_copy(HostSpace(), sim.contacts().state);
  auto off = Kokkos::create_mirror_view_and_copy(HostSpace(), list.offsets);
  auto nbr = Kokkos::create_mirror_view_and_copy(HostSpace(), list.neighbors);
  const ContactLaw& law = sim.contactLaw();
  int active = 0;
  for (int i = 0; i + 1 < static_cast<int>(off.extent(0)); ++i)
    for (int k = off(i); k < off(i + 1); ++k) {
      if (nbr(k) < i || !(st(k).flags & ContactState::kActive)) continue;
      ++active;
      const double fn = -law.kn * g(k).h;
      EXPECT_LT(g(k).h, 0) << "active contacts overlap";
      EXPECT_NEAR(dot(st(k).xi, g(k).d), 0, 1e-12) << "ξ on the tangent plane";
      EXPECT_NEAR(dot(st(k).psi, g(k).d), 0, 1e-12) << "ψ on the tangent plane";
      EXPECT_LE(law.kt * norm(st(k).xi), law.muS * fn * (1 + 1e-12)) << "sliding cone";
      EXPECT_LE(law.kr * norm(st(k).psi), law.muR * fn * (1 + 1e-12)) << "rolling cone";
    }
  return active;
}
}  // namespace

TEST(Simulation, FrictionalRunKeepsSpringsOnTheConesAndIsDeterministic) {
  // F0 = 0, rate control, μ_s = 1, μ_r = 0.5: all contacts frictional.
  Params p = rateParams();
  p.physics.F0 = 0;
  p.physics.mu_s = 1;
  p.physics.mu_r = 0.5;
  p.system.N = 120;
  p.system.phi = 0.5;
  test::displacementSteps(p, choice::Method::Midpoint);
  p.integrator.disp_max = 2e-3;
  Simulation a(p, randomPacking(120, 0.5, 2));
  Simulation b(p, randomPacking(120, 0.5, 2));
  int sliding = 0, sticking = 0;
  for (int n = 0; n < 150; ++n) {
    const StepInfo sa = a.step(), sb = b.step();
    ASSERT_EQ(sa.stress.part[kContact].xy, sb.stress.part[kContact].xy)
        << "same input, same threads";
    if (n % 50 == 49) {
      a.evaluate(), b.evaluate();  // springs constrained at the current positions
      EXPECT_GT(checkContacts(a), 10);
      const ContactCensus c = a.census();
      sliding += c.contacts - c.sticking, sticking += c.sticking;
      EXPECT_EQ(c.frictional, c.contacts) << "F0 = 0: friction in every contact";
    }
  }
  EXPECT_GT(sticking, 0);
  EXPECT_GT(a.strain(), 0.05);
}

TEST(Simulation, SeriesRowsHaveOneValuePerColumn) {
  Params p = rateParams();
  p.system.N = 100;
  p.system.phi = 0.45;
  p.physics.mu_s = 1;
  p.run.strain = 0.02;
  p.run.transient_strain = 0.01;
  p.run.output_strain = 0.01;
  const fs::path dir = test::scratchDir("series_columns");
  runSimulation(p, dir.string());
  std::ifstream in(dir / "series.csv");
  std::string header, row;
  std::getline(in, header);
  int rows = 0;
  auto fields = [](const std::string& s) { return std::count(s.begin(), s.end(), ',') + 1; };
  while (std::getline(in, row)) {
    EXPECT_EQ(fields(row), fields(header)) << row;
    ++rows;
  }
  EXPECT_EQ(rows, 2);
  EXPECT_NE(header.find("frictional_fraction"), std::string::npos);
}

TEST(Simulation, AutoStiffnessNeverSoftensBelowOneForceUnitAtTheTargetOverlap) {
  // A dilute frictional flow (F0 = 0, φ = 0.25): its few contacts stay shallow, so k_n "auto"
  // softens every window; it must stop at (force unit)/overlap_target, here γ̇/0.03.
  Params p = rateParams();
  p.physics.F0 = 0;
  p.physics.mu_s = kInfinity;
  p.physics.mu_r = kInfinity;
  p.system.N = 100;
  p.system.phi = 0.25;
  p.run.output_strain = 0.005;  // adapts every 0.0005 of strain
  test::displacementSteps(p);   // at most once a step: the steps must be shorter than that
  Simulation sim(p, randomPacking(100, 0.25, 3));
  EXPECT_DOUBLE_EQ(sim.knFloor(), p.shear.rate / p.physics.overlap_target);
  bool reached = false;
  while (sim.strain() < 0.1) {
    sim.step();
    ASSERT_GE(sim.kn(), sim.knFloor()) << "strain " << sim.strain();
    reached = reached || sim.kn() == sim.knFloor();
  }
  EXPECT_TRUE(reached) << "the floor was active (k_n " << sim.kn() << ")";
}

TEST(Simulation, AutoStiffnessSoftensOnlyDuringTheTransientWhenAsked) {
  // The dilute flow above softens k_n in every window. With kn_softening "always" it goes on
  // softening after the transient; with "transient" it softens before it and never after, so
  // the averaged window keeps one contact model (k_n may still rise there).
  for (const std::string mode : {"always", "transient"}) {
    Params p = rateParams();
    p.physics.F0 = 0;
    p.physics.mu_s = kInfinity;
    p.physics.mu_r = kInfinity;
    p.physics.kn_softening = *choice::parse<choice::KnSoftening>(mode);
    p.system.N = 100;
    p.system.phi = 0.25;
    p.run.output_strain = 0.005;
    p.run.transient_strain = 0.005;  // 10 windows; the floor lies 22 softenings below the start
    test::displacementSteps(p);      // steps shorter than a window, as above
    Simulation sim(p, randomPacking(100, 0.25, 3));
    int softenedBefore = 0, softenedAfter = 0;
    while (sim.strain() < 0.04) {
      const double kn = sim.kn();
      sim.step();
      if (sim.kn() < kn) ++(sim.strain() < p.run.transient_strain ? softenedBefore : softenedAfter);
    }
    EXPECT_GT(softenedBefore, 0) << mode;
    if (mode == "always")
      EXPECT_GT(softenedAfter, 0);
    else
      EXPECT_EQ(softenedAfter, 0) << "k_n softened in the averaged window";
  }
}

TEST(Simulation, PivotsAreRefactoredEveryRefactorInterval) {
  // solver.refactor_interval = 3: the DILU pivots D̃ change at the steps n with n % 3 == 0 and
  // at each neighbor rebuild (a new sweep order), and are kept bit for bit in between; 1 (the
  // old behaviour) changes them at every step.
  for (const int interval : {3, 1}) {
    Params p;
    p.system.N = 100;
    p.system.phi = 0.45;
    p.shear.control = choice::Control::Stress;
    p.shear.stress = 10;
    p.physics.F0 = 1;
    p.physics.mu_s = 1;
    p.solver.refactor_interval = interval;
    test::displacementSteps(p);  // one solve per step: a step is a factorization's use
    Simulation sim(p, generatePacking(p.system));
    ASSERT_EQ(sim.preconditioner().kind(), PreconditionerKind::Dilu);
    const auto pivots = [&] {
      const auto h =
          Kokkos::create_mirror_view_and_copy(HostSpace(), sim.preconditioner().keptPivots());
      return std::vector<double>(h.data(), h.data() + h.size());
    };
    sim.step();
    std::vector<double> last = pivots();
    ASSERT_FALSE(last.empty());
    const int* list = sim.neighborList().neighbors.data();
    int kept = 0, refactored = 0;
    for (int n = 1; n < 40; ++n) {
      sim.step();
      const std::vector<double> now = pivots();
      const bool rebuilt = sim.neighborList().neighbors.data() != list;
      list = sim.neighborList().neighbors.data();
      const bool due = n % interval == 0 || rebuilt;
      EXPECT_EQ(now != last, due) << "interval " << interval << " step " << n;
      (due ? refactored : kept) += 1;
      last = now;
    }
    if (interval == 1) {
      EXPECT_EQ(kept, 0);
    } else {
      EXPECT_GE(kept, 20) << "most steps keep the pivots";
    }
  }
}
