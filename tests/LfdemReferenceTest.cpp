// SPDX-License-Identifier: BSD-3-Clause
// shearjam with physics.conventions = "lfdem" against LF_DEM's own numbers (tests/data/lfdem/,
// LF_DEM 00fa7cc0; provenance in its README): the first velocity evaluation from frozen
// configurations, its particle velocities, angular velocities, shear rate and stress.
// LF_DEM's frame has the gradient along z: (x, y, z)_LF = (x, z, y) here, and the axis swap
// flips the sign of pseudovectors (Ω∞ = +γ̇/2 e_y there, −γ̇/2 e_z here).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "Shell.hpp"
#include "io/LfdemFile.hpp"
#include "sim/Configuration.hpp"
#include "sim/Simulation.hpp"

using namespace shearjam;

namespace {
const std::string kData = SHEARJAM_SOURCE_DIR "/tests/data/lfdem/";

/// A CSV of LF_DEM's numbers: '#' lines are comments, then a header, then rows.
struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;

  explicit Csv(const std::string& path) {
    std::ifstream in(path);
    EXPECT_TRUE(in) << path;
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();  // written with CRLF
      if (line.empty() || line[0] == '#') continue;
      std::stringstream s(line);
      std::string cell;
      std::vector<std::string> cells;
      while (std::getline(s, cell, ',')) cells.push_back(cell);
      if (names.empty()) {
        names = cells;
        continue;
      }
      std::vector<double> row;
      for (const auto& c : cells) row.push_back(std::stod(c));
      rows.push_back(row);
    }
  }
  double at(std::size_t row, const std::string& name) const {
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == name) return rows.at(row).at(k);
    ADD_FAILURE() << "no column " << name;
    return NAN;
  }
};

/// One LF_DEM case: its configuration, shearjam's inputs for LF_DEM's parameter file, its output.
struct Case {
  std::string configuration, output;
  std::string control = "rate";
  double F0 = 0, stress = 0, muS = 0, muR = 0;
  /// Whether the Y^M stresslet term explains all that is left beyond LF_DEM's rounding (the
  /// kKnownOnly checks); false where a residual is measured and not yet explained.
  bool explained = true;
};

/// LF_DEM's parameter files in shearjam's keys, through the parser as a user's input goes.
Params paramsOf(const Case& c, int N) {
  std::string toml = fmt::format(
      "[system]\nN = {}\n[physics]\nconventions = \"lfdem\"\nF0 = {}\ndebye_length = 0.05\n"
      "mu_s = {}\nmu_r = {}\nkn = 1e4\nkt_ratio = 0.5\nkr_ratio = 0.5\nlub_cutoff = 0.5\n"
      "lub_regularization = 1e-3\n[shear]\ncontrol = \"{}\"\n{}\n"
      "[solver]\ntolerance = 1e-12\n",  // LF_DEM solves directly (Cholesky)
      N, c.F0, c.muS, c.muR, c.control,
      c.control == "stress" ? fmt::format("stress = {}", c.stress) : "rate = 1.0");
  return parseParams(toml, "LfdemReferenceTest " + c.output);
}

/// The one known difference left: LF_DEM's rotational stresslet (its Lubrication::addGUStresslet)
/// takes the Y^M coefficients where Jeffrey's Y^H belong. For equal spheres the pair's sum is the
/// same; for unequal ones it is not. This is LF_DEM's pair sum minus Jeffrey's (the resistance
/// route's), over the lubricating pairs, in shearjam's internal units (6πη0 = 1; ΔΩ non-affine):
///   −2 L [(M_i − H_i) sym(n ⊗ (Ω_i × n)) + (M_j − H_j) sym(n ⊗ (Ω_j × n))],
/// with LF_DEM's coefficients M_i = (10/9)(a_i³ Y^M_11(λ) + a_j³ Y^M_12(1/λ)) (its cYM[0] +
/// cYM[2]), H_i = (4/3)(a_i³ Y^H_11(λ) + a_j³ Y^H_12(1/λ)), M_j, H_j the same from j's side.
Sym3 rotationalStressletShift(const Configuration& c, const View2<double>& W, double xiMax,
                              double delta) {
  auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), c.x);
  auto a = Kokkos::create_mirror_view_and_copy(HostSpace(), c.radius);
  auto w = Kokkos::create_mirror_view_and_copy(HostSpace(), W);
  using R = Resistance;
  const auto g = [](R f, double lam) { return resistanceCoefficient(f, lam); };
  const auto M = [&](double ai, double aj) {
    const double lam = aj / ai;
    return (10.0 / 9) *
           (ai * ai * ai * g(R::YM11_log, lam) + aj * aj * aj * g(R::YM12_log, 1 / lam));
  };
  const auto H = [&](double ai, double aj) {
    const double lam = aj / ai;
    return (4.0 / 3) *
           (ai * ai * ai * g(R::YH11_log, lam) + aj * aj * aj * g(R::YH12_log, 1 / lam));
  };
  Sym3 shift;
  const int N = static_cast<int>(a.extent(0));
  for (int i = 0; i < N; ++i)
    for (int j = i + 1; j < N; ++j) {
      const Vec3 r =
          c.box.separation(Vec3{x(i, 0), x(i, 1), x(i, 2)}, Vec3{x(j, 0), x(j, 1), x(j, 2)});
      const double dist = norm(r), xi = 2 * (dist - a(i) - a(j)) / (a(i) + a(j));
      if (xi <= 0 || xi >= xiMax) continue;  // touching pairs have no G·U stresslet in LF_DEM
      const Vec3 n = r * (-1 / dist);
      const double L = std::log(1 / (xi + delta));
      const Vec3 oi{w(6 * i + 3, 0), w(6 * i + 4, 0), w(6 * i + 5, 0)};
      const Vec3 oj{w(6 * j + 3, 0), w(6 * j + 4, 0), w(6 * j + 5, 0)};
      shift += symOuter(n, cross(oi, n)) * (-2 * L * (M(a(i), a(j)) - H(a(i), a(j))));
      shift += symOuter(n, cross(oj, n)) * (-2 * L * (M(a(j), a(i)) - H(a(j), a(i))));
    }
  return shift;
}

struct Comparison {
  double velocity = 0, angular = 0;  ///< |ΔU| / |U|, |ΔΩ| / |Ω| over all particles (non-affine)
  double rate = 0, etaR = 0;         ///< relative differences
  double N1 = 0, N2 = 0;             ///< differences / η_r (the stress scale)
  double etaRLfdem = 0;
};

Comparison compare(const Case& c, Comparison& rest) {
  const Configuration conf = readLfDemConfiguration(kData + c.configuration);
  const int N = static_cast<int>(conf.radius.extent(0));
  const Params params = paramsOf(c, N);
  Simulation sim(params, conf);
  const StepInfo info = sim.evaluate();
  const Csv particles(kData + c.output + "/particles.csv"), row(kData + c.output + "/data_row.csv");
  EXPECT_EQ(static_cast<int>(particles.rows.size()), N);
  auto W = Kokkos::create_mirror_view_and_copy(HostSpace(), sim.velocities());
  // Velocities are in the run's unit (F0 = 0: a γ̇; else F0/(6πη0a)), as LF_DEM's.
  const double perUnit = 1 / sim.rateUnit();
  double du = 0, u = 0, dw = 0, w = 0;
  for (int i = 0; i < N; ++i) {
    const auto lf = [&](const char* name) { return particles.at(i, name); };
    const Vec3 U{lf("derived_na_velocity_x"), lf("derived_na_velocity_z"),
                 lf("derived_na_velocity_y")};
    const Vec3 O =
        -1.0 * Vec3{lf("derived_na_angular_velocity_x"), lf("derived_na_angular_velocity_z"),
                    lf("derived_na_angular_velocity_y")};
    const Vec3 dU = perUnit * Vec3{W(6 * i, 0), W(6 * i + 1, 0), W(6 * i + 2, 0)} - U;
    const Vec3 dO = perUnit * Vec3{W(6 * i + 3, 0), W(6 * i + 4, 0), W(6 * i + 5, 0)} - O;
    du += dot(dU, dU), u += dot(U, U);
    dw += dot(dO, dO), w += dot(O, O);
  }
  // The Y^M/Y^H stresslet difference in the run's stress unit (η0γ̇ or σ0 = F0/(6πa²): the
  // internal stress unit is F0/(6π) with 6πη0 = 1, so a raw sum S/V is S·6π/(V F0) of it).
  const double kSixPi = 6 * 3.14159265358979323846;
  const Sym3 known = rotationalStressletShift(conf, sim.velocities(), params.physics.lub_cutoff,
                                              params.physics.lub_regularization) *
                     (kSixPi / (conf.box.volume() * sim.rateUnit()));
  Comparison r;
  r.velocity = std::sqrt(du / u), r.angular = std::sqrt(dw / w);
  const double rate = info.rate * perUnit, lfRate = row.at(0, "shear_rate");
  r.rate = rate / lfRate - 1;
  const double toEta = sim.relativeViscosity(Sym3{0, 0, 0, 1, 0, 0}, info.rate) - 1;  // per σ_xy
  const auto differences = [&](Sym3 s, Comparison& d) {
    d.etaRLfdem = row.at(0, "viscosity");
    d.etaR = sim.relativeViscosity(s, info.rate) / d.etaRLfdem - 1;
    // N1 = σxx − σyy, N2 = σyy − σzz here, LF_DEM's (σxx − σzz)/γ̇ and (σzz − σyy)/γ̇ there;
    // small numbers: their differences are measured against η_r, the stress scale.
    d.N1 = ((s.xx - s.yy) * toEta - row.at(0, "N1_viscosity")) / d.etaRLfdem;
    d.N2 = ((s.yy - s.zz) * toEta - row.at(0, "N2_viscosity")) / d.etaRLfdem;
  };
  Sym3 s = info.stress.total();
  differences(s, r);
  rest = r;
  s += known;
  differences(s, rest);
  std::printf(
      "%s: eta_r %.6g (LF_DEM %.6g), rate %+.2e, eta_r %+.2e (%+.2e with LF_DEM's Y^M), N1 %+.2e "
      "(%+.2e), N2 %+.2e (%+.2e), |dU|/|U| %.2e, |dW|/|W| %.2e\n",
      c.output.c_str(), sim.relativeViscosity(info.stress.total(), info.rate), r.etaRLfdem, r.rate,
      r.etaR, rest.etaR, r.N1, rest.N1, r.N2, rest.N2, r.velocity, r.angular);
  return r;
}

// ≤ 1e-3 is the goal; LF_DEM's output has 6 significant digits, and its rotational
// stresslet takes Y^M where Y^H belongs for unequal spheres (~1e-4 of the stress).
constexpr double kGoal = 1e-3;

// With that term added, what is left is LF_DEM's rounding (1e-6) and, under imposed stress, the
// term's share in the rate (ours is set by the Y^H stresslet, its by Y^M): measured 1e-7–3e-5.
constexpr double kKnownOnly = 1e-4;

void expectAgreement(const Case& c) {
  Comparison rest;
  const Comparison r = compare(c, rest);
  EXPECT_LT(std::abs(r.etaR), kGoal);
  EXPECT_LT(std::abs(r.rate), kGoal);
  EXPECT_LT(std::abs(r.N1), kGoal);
  EXPECT_LT(std::abs(r.N2), kGoal);
  EXPECT_LT(r.velocity, kGoal);
  EXPECT_LT(r.angular, kGoal);
  if (!c.explained) return;
  EXPECT_LT(std::abs(rest.etaR), kKnownOnly);
  EXPECT_LT(std::abs(rest.N1), kKnownOnly);
  EXPECT_LT(std::abs(rest.N2), kKnownOnly);
  if (c.control == "rate") {
    EXPECT_LT(std::max(r.velocity, r.angular), kKnownOnly);
  }
}
}  // namespace

TEST(LfdemReference, FrictionlessPackingAtRestIsLubricationAlone) {
  expectAgreement(Case{"B_t0/D3N500VF0.55Bidi1.4_0.5Cubic_1_.dat", "B_t0"});
}

TEST(LfdemReference, SnapshotWithContactsAndRepulsionUnderImposedStress) {
  expectAgreement(
      Case{"A_snapshot/snapA.dat", "A_snapshot/stress_control", "stress", 1.0, 10.0, 1.0, 0.0});
}

// Case A at strain 5 from LF_DEM's own checkpoint (its binary configuration): 522 contacts with
// their sliding springs, 133 of them on the Coulomb cone. The first frozen case with sliding
// friction in the springs (the text files carry no spring state); without the springs η_r would
// be 16.56, with them LF_DEM gives 44.32. Measured: every quantity within the 1e-3 goal (η_r
// +6.7e-4, rate −6.7e-4, N1 −4.0e-4, N2 −1.5e-4, |ΔU|/|U| 4.2e-4, |ΔΩ|/|Ω| 1.5e-4). Beyond the
// Y^M term 4.4e-4 in η_r and 2.6e-4 in N2 are left, ten times the spring-free cases' residual:
// not explained yet, so only the goal is asserted here.
TEST(LfdemReference, CheckpointWithSlidingSpringsUnderImposedStress) {
  Case c{"A_springs/confA5.dat", "A_springs", "stress", 1.0, 10.0, 1.0, 0.0};
  c.explained = false;
  expectAgreement(c);
}

TEST(LfdemReference, SnapshotWithContactsAndRepulsionUnderImposedRate) {
  expectAgreement(
      Case{"A_snapshot/snapA.dat", "A_snapshot/rate_control", "rate", 1.0, 0.0, 1.0, 0.0});
}

// Case R: φ = 0.30, μ_s = μ_r = 1e6 (LF_DEM's "infinite"); springs start unstretched, so the first
// evaluation has normal springs, dashpots and lubrication only.
TEST(LfdemReference, DilutePackingWithContactsAtRest) {
  expectAgreement(
      Case{"R/t0/N500VF0.30_shearjam_seed3_hdr.dat", "R/t0", "rate", 0.0, 0.0, 1e6, 1e6});
}

TEST(LfdemReference, DiluteSnapshotAfterShear) {
  expectAgreement(
      Case{"R/snapshot_strain0.3/snapR.dat", "R/snapshot_strain0.3", "rate", 0.0, 0.0, 1e6, 1e6});
}

// The same evaluation from the command line: `shearjam evaluate` writes what the in-process one
// measured (case B's input), and touches no other file of its directory.
TEST(LfdemReference, EvaluateCommandWritesTheEvaluationAndNothingElse) {
  const auto dir = test::scratchDir("evaluate");
  std::ofstream(dir / "input.toml") << "# a run's input, to be kept\n";
  const test::Outcome o = test::shell(std::string("evaluate ") + SHEARJAM_SOURCE_DIR +
                                      "/inputs/lfdem_frozen_B.toml --out " + dir.string());
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_EQ(test::slurp(dir / "input.toml"), "# a run's input, to be kept\n");
  const std::string json = test::slurp(dir / "evaluation.json");
  const auto at = json.find("\"eta_r\": ");
  ASSERT_NE(at, std::string::npos) << json;
  const double etaR = std::stod(json.substr(at + 9));
  EXPECT_LT(std::abs(etaR / 16.5535 - 1), kGoal) << "LF_DEM's t = 0 row of case B";
  const Csv lfdem(kData + "B_t0/particles.csv");
  std::istringstream csv(test::slurp(dir / "evaluation.csv"));
  int rows = -1;  // the header
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, static_cast<int>(lfdem.rows.size()));
  std::filesystem::remove_all(dir);
}
