// SPDX-License-Identifier: BSD-3-Clause
// The model conventions (physics.conventions and its keys, docs/conventions.md), each on
// two spheres against an analytic or independently written form, for size ratios 1.4 and 1/1.4:
// X^A without its log term; the E∞ forcing over the contact lever against Jeffrey's G:E∞ and
// H:E∞ (LF_DEM's form); the one-body stresslet; springs × (a_i + a_j)/2; the rolling lever.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "config/Params.hpp"
#include "observables/Stress.hpp"
#include "physics/PairForces.hpp"
#include "physics/ResistanceOperator.hpp"

using namespace shearjam;
using R = Resistance;

namespace {
constexpr double kFourPiEta = 2.0 / 3, kEightPiEta = 4.0 / 3;  // units: 6πη0 = 1
constexpr double kTol = 1e-10;  // round-off of gaps taken from centres near 20a

double g(R f, double lam) {
  return resistanceCoefficient(f, lam);
}

/// Sphere i (radius 1) and j (radius λ) at gap ξ(1+λ)/2 along d, with their operator
/// (ξ_max = 1, δ = 0: the bare functions).
struct TwoSpheres {
  View1<double> a{"two::a", 2};
  NeighborList list;
  PairGeometries geom;
  ResistanceOperator op;

  TwoSpheres(double lam, double xi, const Vec3& d, bool squeezeLog, bool contactLever,
             double delta = 0) {
    Positions x("two::x", 2);
    auto hx = Kokkos::create_mirror_view(x);
    auto ha = Kokkos::create_mirror_view(a);
    const Vec3 c{20, 20, 20}, cj = c + d * ((1 + lam) * (1 + xi / 2));
    hx(0, 0) = c.x, hx(0, 1) = c.y, hx(0, 2) = c.z;
    hx(1, 0) = cj.x, hx(1, 1) = cj.y, hx(1, 2) = cj.z;
    ha(0) = 1, ha(1) = lam;
    Kokkos::deep_copy(x, hx), Kokkos::deep_copy(a, ha);
    const Box box{40, 40, 40, 0};
    buildNeighborList(box, x, a, 1.0, 0.1, list);
    computePairGeometry(box, x, a, list, geom);
    op.radius = a, op.list = list, op.sixPiEta = 1;
    op.squeezeLog = squeezeLog, op.contactLever = contactLever;
    op.update(geom, 1.0, delta);
  }

  /// b = R_FE:E∞ of simple shear at γ̇ = 1 on sphere i: force, torque.
  void forcing(Vec3& f, Vec3& t) const {
    View2<double> b("two::b", 12, 1);
    op.affineForcing(geom, 1.0, b, 0);
    auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), b);
    f = Vec3{h(0, 0), h(1, 0), h(2, 0)}, t = Vec3{h(3, 0), h(4, 0), h(5, 0)};
  }
};

/// |got − want| ≤ tol · scale per component (scale: the mode's magnitude, as want may be 0).
void expectVec(const Vec3& got, const Vec3& want, const std::string& what, double scale = 0,
               double tol = kTol) {
  if (scale == 0) scale = norm(want);
  EXPECT_NEAR(got.x, want.x, tol * scale) << what;
  EXPECT_NEAR(got.y, want.y, tol * scale) << what;
  EXPECT_NEAR(got.z, want.z, tol * scale) << what;
}

/// Jeffrey's sum over the pair in LF_DEM's form: sphere i's coefficient plus the cross term,
/// scale (a_i^p f(λ) + a_j^p f'(1/λ)), radii 1 and λ.
double pairSum(double scale, int p, double lam, double self, double cross) {
  return scale * (self + std::pow(lam, p) * cross);
}
}  // namespace

TEST(Conventions, SqueezeWithoutItsLogTermIsTheLeadingInverseGapAlone) {
  for (double lam : {1.4, 1 / 1.4}) {
    const double xi = 0.2, delta = 1e-3, ai = 1, aj = lam, h = xi * (ai + aj) / 2;
    const Vec3 d{0, 1, 0};
    const PairResistance full = pairResistance(ai, aj, d, h, 1.0, 0.5, delta, true);
    const PairResistance lead = pairResistance(ai, aj, d, h, 1.0, 0.5, delta, false);
    EXPECT_NEAR(lead.XA, ai * g(R::XA_inv, lam) / (xi + delta), kTol) << lam;
    EXPECT_NEAR(full.XA - lead.XA, ai * g(R::XA_log, lam) * std::log(1 / (xi + delta)), kTol);
    // Only X^A changes: the shear and rotation modes are Jeffrey–Onishi's in both conventions.
    EXPECT_EQ(full.YA, lead.YA);
    EXPECT_EQ(full.YBi, lead.YBi);
    EXPECT_EQ(full.YBj, lead.YBj);
    EXPECT_EQ(full.YCii, lead.YCii);
    EXPECT_EQ(full.YCij, lead.YCij);
  }
}

// LF_DEM's R_FE:E∞ (its Lubrication::calcGEHE_squeeze_tangential), from Jeffrey's functions:
//   F_i = (X^G − 2Y^G)(n·E·n) n + 2 Y^G E·n,  T_i = −2 Y^H (n·E)×n
// with X^G = 4πη(a_i² X^G_11(λ) + a_j² X^G_11(1/λ)), Y^G likewise, Y^H = 8πη(a_i³ Y^H_11(λ) +
// a_j³ Y^H_12(1/λ)). The contact-lever forcing must be exactly this at every gap, and the rigid
// rotation of simple shear must drop out of it.
TEST(Conventions, ContactLeverForcingIsJeffreysGAndHAtEveryGap) {
  const double s = std::sqrt(0.5);
  for (double lam : {1.4, 1 / 1.4})
    for (double xi : {0.05, 0.3})
      for (bool log : {true, false}) {
        const double L = std::log(1 / xi), logOn = log ? 1.0 : 0.0;
        const double XG =
            pairSum(kFourPiEta, 2, lam, g(R::XG_inv, lam) / xi + logOn * g(R::XG_log, lam) * L,
                    g(R::XG_inv, 1 / lam) / xi + logOn * g(R::XG_log, 1 / lam) * L);
        const double YG = pairSum(kFourPiEta, 2, lam, g(R::YG_log, lam), g(R::YG_log, 1 / lam)) * L;
        const double YH =
            pairSum(kEightPiEta, 3, lam, g(R::YH11_log, lam), g(R::YH12_log, 1 / lam)) * L;
        const std::string what = "lambda " + std::to_string(lam) + " xi " + std::to_string(xi) +
                                 (log ? " with" : " without") + " the log term";
        for (const Vec3& n : {Vec3{0, 1, 0}, Vec3{s, s, 0}, Vec3{0.6, 0, 0.8}}) {
          const Vec3 En{0.5 * n.y, 0.5 * n.x, 0};  // E∞ of simple shear: E_xy = 1/2
          const double nEn = dot(n, En);
          Vec3 f, t;
          TwoSpheres(lam, xi, n, log, true).forcing(f, t);
          expectVec(f, (XG - 2 * YG) * nEn * n + 2 * YG * En, "force, " + what, XG);
          expectVec(t, -2 * YH * cross(En, n), "torque, " + what, YH);
        }
      }
}

TEST(Conventions, SeparationLeverForcingScalesTheStrainWithTheCentreDistance) {
  // The separation lever takes the shear's relative velocity at |r_ij|: the contact form times
  // |r_ij|/(a_i + a_j) = 1 + ξ/2, rigid rotation included, which the truncated functions cancel
  // only at the contact lever. The two agree as ξ → 0 and differ at ξ = 0.3.
  for (double lam : {1.4, 1 / 1.4}) {
    Vec3 fc, tc, fs, ts;
    const double xi = 1e-9;
    TwoSpheres(lam, xi, {0, 1, 0}, true, true).forcing(fc, tc);
    TwoSpheres(lam, xi, {0, 1, 0}, true, false).forcing(fs, ts);
    expectVec(fs, fc, "force near contact", 0, xi);
    expectVec(ts, tc, "torque near contact", 0, xi);
    TwoSpheres(lam, 0.3, {0, 1, 0}, true, true).forcing(fc, tc);
    TwoSpheres(lam, 0.3, {0, 1, 0}, true, false).forcing(fs, ts);
    EXPECT_GT(std::abs(fs.x / fc.x - 1), 1e-3) << lam;
  }
}

TEST(Conventions, ContactLeverDrivesATouchingPairAsADashpotOnTheCentres) {
  // LF_DEM's contact dashpot (ContactDashpot::getRFU_Uinf): the ξ = 0 resistance applied to
  // the centres' U∞, the torque the contact-point couple a_i n × F (not Y^B, Y^C).
  const double s = std::sqrt(0.5);
  for (double lam : {1.4, 1 / 1.4})
    for (const Vec3& n : {Vec3{0, 1, 0}, Vec3{s, s, 0}, Vec3{0.6, 0, 0.8}}) {
      Vec3 fc, tc, fs, ts;
      TwoSpheres(lam, -0.01, n, false, true, 1e-3).forcing(fc, tc);
      TwoSpheres(lam, -0.01, n, false, false, 1e-3).forcing(fs, ts);
      expectVec(fc, fs, "the force of the separation lever");
      expectVec(tc, cross(n, fc), "a_i n x F", norm(fc));
    }
}

TEST(Conventions, OneBodyStressletIsTheEinsteinTermOfEachSphere) {
  for (double lam : {1.4, 1 / 1.4}) {
    TwoSpheres pair(lam, 0.2, {0, 1, 0}, true, false);
    View2<double> W("two::W", 12, 1);
    HydroStressSum sum;
    sum.radius = pair.a, sum.list = pair.list, sum.geom = pair.geom, sum.lub = pair.op.pairs;
    sum.W = W, sum.rate = 2.0, sum.sixPiEta = 1;
    const Sym3 with = computeStress(sum).part[kHydro];
    sum.oneBody = false;
    const Sym3 without = computeStress(sum).part[kHydro];
    // (20/3)πη a³ E∞_xy per sphere, πη = 1/6 here, E∞_xy = γ̇/2 = 1.
    const double einstein = (20.0 / 3) / 6 * (1 + lam * lam * lam) * 1.0;
    EXPECT_NEAR(with.xy - without.xy, einstein, kTol * einstein) << lam;
    EXPECT_EQ(with.xx, without.xx);
    EXPECT_EQ(with.yy, without.yy);
  }
}

namespace {
/// A contact along n = e_y with overlap δ = 0.01, stretches ξ and ψ stored from i's side.
struct Touching {
  PairGeometry g;
  ContactState s;
  Touching(double ai, double aj) {
    g.d = Vec3{0, 1, 0}, g.h = -0.01, g.rij = g.d * -(ai + aj + g.h);
    s.xi = Vec3{1e-3, 0, 2e-3}, s.psi = Vec3{-2e-3, 0, 1e-3}, s.flags = ContactState::kActive;
  }
};

ContactLaw law(bool meanRadius, bool radii) {
  ContactLaw c;
  c.kn = 1e4, c.kt = 5e3, c.kr = 4e3, c.muS = 1e9, c.muR = 1e9;
  c.meanRadiusSprings = meanRadius, c.rollingOverRadii = radii;
  return c;
}
}  // namespace

TEST(Conventions, MeanRadiusSpringsScaleEveryStiffnessByTheMeanRadius) {
  const std::vector<std::pair<double, double>> pairings = {{1, 1}, {1, 1.4}, {1.4, 1}, {1.4, 1.4}};
  for (const auto& [ai, aj] : pairings) {
    const Touching c(ai, aj);
    Vec3 f0, t0, f1, t1;
    law(false, false).onFirst(c.g, ai, aj, c.s, 1.0, f0, t0);
    law(true, false).onFirst(c.g, ai, aj, c.s, 1.0, f1, t1);
    const double k = (ai + aj) / 2;
    expectVec(f0, Vec3{0, -1e4 * 0.01, 0} + 5e3 * c.s.xi, "plain springs");  // −k_n δ n + k_t ξ
    expectVec(f1, f0 * k, "scaled force");
    expectVec(t1, t0 * k, "scaled torque");
    // The Coulomb cone scales with the same normal force: a stretch at μ_s F_n stays on it.
    ContactLaw capped = law(true, false);
    capped.muS = 0.5;
    ContactState s = c.s;
    s.xi = Vec3{1, 0, 0};  // far beyond the cone
    capped.constrain(c.g, ai, aj, s);
    EXPECT_NEAR(capped.kt * k * norm(s.xi), 0.5 * 1e4 * k * 0.01, 1e-9) << ai << " " << aj;
  }
}

TEST(Conventions, RollingCoupleOverTheRadiiOrTheReducedRadius) {
  const double ai = 1.0, aj = 1.4, aij = 2 * ai * aj / (ai + aj);
  const Touching c(ai, aj);
  const ContactLaw noSliding = [] {
    ContactLaw l = law(false, false);
    l.kt = 0;
    return l;
  }();
  for (bool radii : {false, true}) {
    ContactLaw l = noSliding;
    l.rollingOverRadii = radii;
    Vec3 fi, ti, fj, tj;
    l.onFirst(c.g, ai, aj, c.s, 1.0, fi, ti);
    PairGeometry fromJ = c.g;  // the same pair seen from j: n → −n, r → −r
    fromJ.d = -c.g.d, fromJ.rij = -c.g.rij;
    l.onFirst(fromJ, aj, ai, c.s, -1.0, fj, tj);
    const Vec3 couple = cross(c.g.d, -l.kr * c.s.psi);  // n × F_r
    expectVec(ti, (radii ? ai : aij) * couple, radii ? "T_i = a_i n x F_r" : "T_i = a_ij n x F_r");
    expectVec(tj, -(radii ? aj : aij) * couple,
              radii ? "T_j = -a_j n x F_r" : "T_j = -a_ij n x F_r");
    expectVec(fi, Vec3{0, -l.kn * 0.01, 0}, "the couple carries no force");
  }
}

namespace {
/// one_body_stresslet, squeeze_log_term, stresslet_lever, stresslet, spring_scaling,
/// rolling_lever, repulsion_scaling, integrator.slip_bound, spring_turning, in that order.
void expectConventions(const Params& p, const std::vector<std::string>& want) {
  const Params::Physics& ph = p.physics;
  using choice::name;
  const std::vector<std::string> got = {
      name(ph.one_body_stresslet), name(ph.squeeze_log_term),     name(ph.stresslet_lever),
      name(ph.stresslet),          name(ph.spring_scaling),       name(ph.rolling_lever),
      name(ph.repulsion_scaling),  name(p.integrator.slip_bound), name(ph.spring_turning)};
  EXPECT_EQ(got, want);
}
}  // namespace

TEST(Conventions, LfdemPresetSetsEveryConventionAndGivenKeysWin) {
  const Params plain = parseParams("", "t");
  EXPECT_EQ(plain.physics.conventions, choice::Conventions::Shearjam);
  expectConventions(plain, {"einstein", "included", "separation", "dipole", "none", "reduced",
                            "plain", "friction", "rotate"});
  const Params lf = parseParams("[physics]\nconventions = \"lfdem\"\n", "t");
  expectConventions(lf, {"none", "dropped", "contact", "resistance", "mean_radius", "radii",
                         "lfdem", "sliding", "project"});
  // Params built in code: the field alone changes nothing; presetConventions sets the rest.
  Params inCode;
  inCode.physics.conventions = choice::Conventions::Lfdem;
  expectConventions(inCode, {"einstein", "included", "separation", "dipole", "none", "reduced",
                             "plain", "friction", "rotate"});
  presetConventions(inCode);
  expectConventions(inCode, {"none", "dropped", "contact", "resistance", "mean_radius", "radii",
                             "lfdem", "sliding", "project"});

  // LF_DEM's slip source and corrector contacts go with its displacement rule: not under error
  // control (rkc, the default), and never over a given key.
  EXPECT_EQ(lf.integrator.slip_source, choice::SlipSource::Start);
  const std::string heun = "[physics]\nconventions = \"lfdem\"\n[integrator]\nmethod = \"heun\"\n";
  EXPECT_EQ(parseParams(heun, "t").integrator.slip_source, choice::SlipSource::LastStep);
  EXPECT_EQ(parseParams(heun, "t").integrator.stage_contacts, choice::StageContacts::Stage);
  EXPECT_EQ(lf.integrator.stage_contacts, choice::StageContacts::Start);
  const std::string euler =
      "[physics]\nconventions = \"lfdem\"\n[integrator]\nmethod = \"euler\"\n";
  EXPECT_EQ(parseParams(euler, "t").integrator.stage_contacts, choice::StageContacts::Start)
      << "Euler has no stage";
  EXPECT_EQ(parseParams(heun, "t", {"integrator.slip_source=start"}).integrator.slip_source,
            choice::SlipSource::Start);
  EXPECT_EQ(parseParams("[integrator]\nmethod = \"heun\"\n", "t").integrator.slip_source,
            choice::SlipSource::Start);

  // One convention switched back, in the file or on the command line.
  const Params one =
      parseParams("[physics]\nconventions = \"lfdem\"\none_body_stresslet = \"einstein\"\n", "t");
  EXPECT_EQ(one.physics.one_body_stresslet, choice::OneBodyStresslet::Einstein);
  EXPECT_EQ(one.physics.squeeze_log_term, choice::SqueezeLogTerm::Dropped);
  const Params set =
      parseParams("[physics]\nconventions = \"lfdem\"\n", "t",
                  {"physics.stresslet_lever=separation", "physics.stresslet=dipole"});
  EXPECT_EQ(set.physics.stresslet_lever, choice::StressletLever::Separation);
  EXPECT_EQ(set.physics.stresslet, choice::Stresslet::Dipole);

  // The resolved input keeps every convention: it reads back the same without the preset.
  const Params again = parseParams(toToml(lf), "resolved");
  EXPECT_EQ(toToml(again), toToml(lf));
}

TEST(Conventions, ContactLeverNeedsTheResistanceStresslet) {
  try {
    parseParams("[physics]\nstresslet_lever = \"contact\"\nstresslet = \"dipole\"\n", "in.toml");
    FAIL() << "accepted a dipole stresslet with the contact lever";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("in.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("physics.stresslet_lever"), std::string::npos) << m;
    EXPECT_NE(m.find("resistance"), std::string::npos) << m;
  }
  // Given alone, the contact lever brings its stresslet route.
  EXPECT_EQ(parseParams("[physics]\nstresslet_lever = \"contact\"\n", "t").physics.stresslet,
            choice::Stresslet::Resistance);
  try {
    parseParams("[physics]\nconventions = \"LF_DEM\"\n", "in.toml");
    FAIL() << "accepted an unknown convention";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"lfdem\""), std::string::npos) << e.what();
  }
}
