// SPDX-License-Identifier: BSD-3-Clause
// Frictional contacts against analytic expectations: the sliding and rolling springs and their
// Coulomb cones, signs, dissipation, rigid rotation, history through rebuilds and wraps, pruning.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "TestSystems.hpp"
#include "observables/Rattlers.hpp"
#include "observables/Stress.hpp"
#include "physics/ContactStepLimits.hpp"
#include "physics/PairForces.hpp"

using namespace shearjam;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Two (or more) spheres driven with prescribed velocities through the real kernels:
/// geometry → constrain springs → forces; then springs += (U_t, U_r) dt.
struct Rig {
  Box box{20, 20, 20, 0};
  Positions x;
  View1<double> a;
  NeighborList list;
  PairGeometries geom;
  ContactHistory history;
  View2<double> repulsion, contact;  ///< each term's sums, 6 rows per particle (force, torque)
  PairVirials virials;
  View2<double> W;
  PairForceModel model;
  double rate = 0;

  explicit Rig(const std::vector<double>& radii) {
    const int N = static_cast<int>(radii.size());
    x = Positions("rig::x", N);
    a = View1<double>("rig::a", N);
    repulsion = View2<double>("rig::repulsion", 6 * N, 1);
    contact = View2<double>("rig::contact", 6 * N, 1);
    W = View2<double>("rig::W", 6 * N, 1);
    auto ha = Kokkos::create_mirror_view(a);
    for (int i = 0; i < N; ++i) ha(i) = radii[i];
    Kokkos::deep_copy(a, ha);
  }
  void place(const std::vector<Vec3>& r) {
    auto hx = Kokkos::create_mirror_view(x);
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Vec3 w = box.wrap(r[i]);
      hx(i, 0) = w.x, hx(i, 1) = w.y, hx(i, 2) = w.z;
    }
    Kokkos::deep_copy(x, hx);
  }
  void velocity(int i, const Vec3& u, const Vec3& omega) {
    auto hw = Kokkos::create_mirror_view_and_copy(HostSpace(), W);
    hw(6 * i, 0) = u.x, hw(6 * i + 1, 0) = u.y, hw(6 * i + 2, 0) = u.z;
    hw(6 * i + 3, 0) = omega.x, hw(6 * i + 4, 0) = omega.y, hw(6 * i + 5, 0) = omega.z;
    Kokkos::deep_copy(W, hw);
  }
  void rebuild() {
    const NeighborList old = list;
    buildNeighborList(box, x, a, 0.5, 0.3, list);
    carryContactHistory(old, history.state, list, history);
  }
  void evaluate() {
    computePairGeometry(box, x, a, list, geom);
    constrainContacts(model.contact, list, geom, a, history);
    virials.term[kRepulsionTerm] =
        addPairTerm("rig::repulsion", model.repulsion, a, list, geom, repulsion, 0, true);
    virials.term[kContactTerm] = addPairTerm("rig::contact", ContactTerm{model.contact, history}, a,
                                             list, geom, contact, 0, true);
  }
  void advance(double dt) {
    advanceContacts(list, geom, a, W, rate, dt, history.state, history.state);
  }
  /// The contact force and torque on i, and the repulsion on i.
  Vec3 force(int i) const { return rows(contact, 6 * i); }
  Vec3 torque(int i) const { return rows(contact, 6 * i + 3); }
  Vec3 repulsionOn(int i) const { return rows(repulsion, 6 * i); }
  static Vec3 rows(const View2<double>& b, int r) {
    auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), b);
    return {h(r, 0), h(r + 1, 0), h(r + 2, 0)};
  }
  /// The stored state of pair (i, j), i < j.
  ContactState state(int i, int j) const {
    auto off = Kokkos::create_mirror_view_and_copy(HostSpace(), list.offsets);
    auto nbr = Kokkos::create_mirror_view_and_copy(HostSpace(), list.neighbors);
    auto s = Kokkos::create_mirror_view_and_copy(HostSpace(), history.state);
    for (int k = off(i); k < off(i + 1); ++k)
      if (nbr(k) == j) return s(k);
    ADD_FAILURE() << "pair " << i << "," << j << " not listed";
    return {};
  }
};

void expectVec(const Vec3& got, const Vec3& want, double tol, const char* what) {
  EXPECT_NEAR(got.x, want.x, tol) << what;
  EXPECT_NEAR(got.y, want.y, tol) << what;
  EXPECT_NEAR(got.z, want.z, tol) << what;
}

ContactLaw law(double kn, double muS, double muR) {
  ContactLaw c;
  c.kn = kn, c.kt = 0.5 * kn, c.kr = 0.5 * kn, c.muS = muS, c.muR = muR;
  return c;
}

}  // namespace

TEST(Repulsion, AmplitudeFollowsTheChosenRadiusScaling) {
  // Spheres of radii 1 and 1.4 at gap h along x: |F_R| = F0 c(a_i, a_j) e^{-h/λ}, with c = 1
  // (plain), 2 a_i a_j/(a_i + a_j) = 7/6 (Derjaguin) or a_i a_j/(a_i + a_j) = 7/12 (LF_DEM).
  const double F0 = 1.3, lambda = 0.05, h = 0.03;
  const struct {
    double factor, c;
    const char* name;
  } cases[3] = {{0, 1, "plain"}, {2, 7.0 / 6, "derjaguin"}, {1, 7.0 / 12, "lfdem"}};
  for (const auto& k : cases) {
    Rig rig({1, 1.4});
    rig.model.repulsion.F0 = F0, rig.model.repulsion.debyeLength = lambda;
    rig.model.repulsion.radiusFactor = k.factor;
    rig.place({{10, 10, 10}, {12.4 + h, 10, 10}});
    rig.rebuild();
    rig.evaluate();
    const double want = F0 * k.c * std::exp(-h / lambda);
    expectVec(rig.repulsionOn(0), {-want, 0, 0}, 1e-14, k.name);  // pushes i away from j
    expectVec(rig.repulsionOn(1), {want, 0, 0}, 1e-14, k.name);
  }
  // LF_DEM's convention: two radius-1 spheres in contact repel with F0/2.
  Rig rig({1, 1});
  rig.model.repulsion.F0 = F0, rig.model.repulsion.radiusFactor = 1;
  rig.place({{10, 10, 10}, {12 - 1e-3, 10, 10}});
  rig.rebuild();
  rig.evaluate();
  expectVec(rig.repulsionOn(0), {-F0 / 2, 0, 0}, 1e-14, "lfdem at contact");
}

TEST(Contacts, SlidingForceGrowsAsKtTimesSlipThenStaysOnTheCone) {
  // i at the origin side, j along +x (n = e_x), overlap δ; j slides along +z at v.
  const double delta = 0.01, kn = 100, muS = 0.5, v = 1, dt = 1e-4;
  Rig rig({1, 1});
  rig.model.contact = law(kn, muS, 0);
  rig.place({{10, 10, 10}, {12 - delta, 10, 10}});
  rig.velocity(1, {0, 0, v}, {});
  rig.rebuild();
  const double kt = rig.model.contact.kt, fn = kn * delta, cone = muS * fn;
  double work = 0, dissipated = 0;
  for (int n = 0; n <= 300; ++n) {
    rig.evaluate();
    const double fs = std::min(kt * n * v * dt, cone);  // F_s = k_t ξ, |F_s| ≤ μ_s F_n
    const Vec3 fi = rig.force(0), fj = rig.force(1);
    ASSERT_NEAR(fi.z, fs, 1e-12 * kn) << "step " << n << ": drags i along j's slip (+z)";
    ASSERT_NEAR(fi.x, -fn, 1e-12 * kn) << "normal force pushes i away from j";
    expectVec(fj, -1.0 * fi, 1e-12 * kn, "equal and opposite");
    // T_i = a_i n × F_s = −a_i F_s e_y; T_j = a_j n × F_s,i (both surfaces turn the same way).
    expectVec(rig.torque(0), {0, -fs, 0}, 1e-12 * kn, "sliding torque on i");
    expectVec(rig.torque(1), {0, -fs, 0}, 1e-12 * kn, "sliding torque on j");
    const ContactState s = rig.state(0, 1);
    if (n != 100) {  // n* = 100 exactly is a round-off tie
      EXPECT_EQ(bool(s.flags & ContactState::kSliding), n > 100) << n;
    }
    // The driver moves j against −F_s: power F_s v. Spring energy ½ k_t |ξ|².
    const double energy = 0.5 * kt * dot(s.xi, s.xi);
    dissipated = work - energy;
    EXPECT_GE(dissipated, -0.5 * kt * v * v * dt * dt * (n + 1)) << "explicit-step error only";
    work += fs * v * dt;
    rig.advance(dt);
  }
  // Sliding from n* = cone/(k_t v dt) = 100 to 300 dissipates μ_s F_n v Δt.
  EXPECT_NEAR(dissipated, cone * v * 200 * dt, 0.02 * cone * v * 200 * dt);
  // Reverse the slip: the spring unloads from the cone at k_t v, passes zero, reaches −μ_s F_n.
  rig.velocity(1, {0, 0, -v}, {});
  for (int n = 0; n <= 300; ++n) {
    rig.evaluate();
    ASSERT_NEAR(rig.force(0).z, std::max(cone - kt * n * v * dt, -cone), 1e-12 * kn) << n;
    rig.advance(dt);
  }
}

namespace {
/// Radii 1 and 1.4 along x, overlapping by δ: j slides along +z at v, i spins about +y at w;
/// evaluated once (the springs just started). `lfdem`: LF_DEM's mean-radius springs.
Rig slidingSpinningPair(double kn, double delta, double muS, double muR, double fcl, double v,
                        double w, bool lfdem) {
  Rig rig({1, 1.4});
  rig.model.contact = law(kn, muS, muR);
  rig.model.contact.meanRadiusSprings = lfdem;
  rig.model.contact.criticalLoad = fcl;
  rig.place({{10, 10, 10}, {12.4 - delta, 10, 10}});
  rig.velocity(0, {}, {0, w, 0});
  rig.velocity(1, {0, 0, v}, {});
  rig.rebuild();
  rig.evaluate();
  return rig;
}
}  // namespace

TEST(Contacts, AStretchChangeIsBoundedByItsConesDiameterOnlyWhenAsked) {
  // Radii 1 and 1.4 along x (n = e_x), overlap δ, LF_DEM's springs (k × 1.2) and a critical load:
  // the cones hold μ (k_n 1.2 δ − F_CL) / (k 1.2). j slides along +z at v, i spins about +y at w:
  // U_t = (v + a_i w) e_z, |U_r| = a_ij w. Times dt, each stretch change, at most twice its cone
  // when the law is passed (the step's error estimate under error_model = "stiff").
  const double kn = 100, delta = 0.01, muS = 0.5, muR = 0.1, fcl = 0.2, v = 1, w = 0.5;
  Rig rig = slidingSpinningPair(kn, delta, muS, muR, fcl, v, w, true);
  const ContactLaw& c = rig.model.contact;
  const double load = kn * 1.2 * delta - fcl;
  const double slidingCone = muS * load / (c.kt * 1.2), rollingCone = muR * load / (c.kr * 1.2);
  const double ut = v + 1.0 * w, ur = (2 * 1.4 / 2.4) * w;
  auto slip = [&](double dt, bool sliding, bool rolling, const ContactLaw* cones) {
    return largestContactSlip(rig.list, rig.geom, rig.a, rig.W, 0, rig.history.state, sliding,
                              rolling, dt, cones);
  };
  EXPECT_NEAR(slip(1, true, true, nullptr), ut, 1e-12) << "the largest slip velocity";
  EXPECT_NEAR(slip(1e-3, true, true, &c), 1e-3 * ut, 1e-14) << "both inside their cones";
  EXPECT_NEAR(slip(0.1, true, true, nullptr), 0.1 * ut, 1e-13);
  EXPECT_NEAR(slip(0.1, true, true, &c), 2 * slidingCone, 1e-14) << "the sliding cone binds";
  EXPECT_NEAR(slip(0.1, false, true, &c), 2 * rollingCone, 1e-14) << "the rolling cone binds";
  EXPECT_NEAR(slip(1e-3, false, true, &c), 1e-3 * ur, 1e-14);
  rig.model.contact.criticalLoad = 2;  // above k_n 1.2 δ: no friction acts, no stretch is kept
  rig.evaluate();
  EXPECT_EQ(slip(0.1, true, true, &rig.model.contact), 0.0);
  EXPECT_NEAR(slip(0.1, true, true, nullptr), 0.1 * ut, 1e-13) << "unbounded, still measured";
}

TEST(Contacts, TheOnsetSlipIsThatOfSpringsNotYetLoaded) {
  // The rig of the test above: U_t = (v + a_i w) e_z, |U_r| = a_ij w. At the contact's first
  // evaluation both stretches are zero: the onset slip is the larger of the two where both
  // springs act (finite cones or infinite), and each alone where only its friction acts. A spring
  // that has loaded (after one advance), or a load below F_CL: none.
  const double kn = 100, delta = 0.01, v = 1, w = 0.5;
  const double ut = v + 1.0 * w, ur = (2 * 1.4 / 2.4) * w;
  auto onset = [&](double muS, double muR, double fcl, int advances) {
    Rig rig = slidingSpinningPair(kn, delta, muS, muR, fcl, v, w, false);
    for (int n = 0; n < advances; ++n) rig.advance(1e-3), rig.evaluate();
    return largestOnsetSlip(rig.list, rig.geom, rig.a, rig.W, 0, rig.history.state,
                            rig.model.contact);
  };
  EXPECT_NEAR(onset(0.5, 0.1, 0, 0), std::max(ut, ur), 1e-12);
  EXPECT_NEAR(onset(0.5, 0, 0, 0), ut, 1e-12) << "sliding alone";
  EXPECT_NEAR(onset(0, 0.1, 0, 0), ur, 1e-12) << "no sliding friction: rolling alone";
  EXPECT_NEAR(onset(kInf, 0.1, 0, 0), std::max(ut, ur), 1e-12) << "an infinite sliding cone";
  EXPECT_NEAR(onset(kInf, kInf, 0, 0), std::max(ut, ur), 1e-12) << "both cones infinite";
  EXPECT_EQ(onset(0.5, 0.1, 0, 1), 0.0) << "the springs have loaded";
  EXPECT_EQ(onset(0.5, 0.1, 2, 0), 0.0) << "below the critical load no friction acts";
}

TEST(Contacts, AStepRunsPastALoadedSpringsReleaseByTheAllowanceOverItsJump) {
  // The rig above at μ = ∞ with LF_DEM's springs (scale 1.2), loaded for n advances of dt:
  // |ξ| = n dt U_t, |ψ| = n dt U_r. j then also parts along n = e_x at v_n, so h = −δ reaches 0 at
  // t* = δ/v_n, where the springs' forces vanish and the pair's relative velocity jumps by
  // J = (1/a_i + 1/a_j) 1.2 (k_t |ξ| + k_r |ψ|). The step may run to t* + allowance/J. A pair
  // that approaches, or whose springs carry nothing, bounds nothing.
  const double kn = 100, delta = 0.01, v = 1, w = 0.5, dt = 1e-3, allowance = 3.6e-3;
  const int n = 5;
  const double ut = v + 1.0 * w, ur = (2 * 1.4 / 2.4) * w;
  const double none = std::numeric_limits<double>::max();
  auto step = [&](double vn, int advances) {
    Rig rig = slidingSpinningPair(kn, delta, kInf, kInf, 0, v, w, true);
    for (int k = 0; k < advances; ++k) rig.advance(dt), rig.evaluate();
    rig.velocity(1, {vn, 0, v}, {});
    return longestStepPastReleases(rig.list, rig.geom, rig.a, rig.W, 0, rig.history.state,
                                   rig.model.contact, allowance);
  };
  const ContactLaw c = law(kn, kInf, kInf);
  const double jump = (1 + 1 / 1.4) * 1.2 * (c.kt * n * dt * ut + c.kr * n * dt * ur);
  for (const double vn : {0.5, 2.0}) {
    const double want = delta / vn + allowance / jump;
    EXPECT_NEAR(step(vn, n), want, 1e-12 * want) << "parting at " << vn;
  }
  EXPECT_EQ(step(-0.5, n), none) << "approaching";
  EXPECT_EQ(step(0.5, 0), none) << "no load: nothing jumps";
}

TEST(Contacts, AStepRunsPastAnApproachingPairsPredictedTouchByTheAllowanceOverItsSlip) {
  // The rig above apart, at gap h, with j closing along n = e_x at v_n < 0: it touches at
  // t* = h/(−v_n), where its springs start to load and halt its slip, U_t = (v + a_i w) e_z or
  // |U_r| = a_ij w (each where its friction acts). The step may run to t* + allowance/slip. A
  // pair that parts, or one already touching, bounds nothing; nor does a frictionless law.
  const double kn = 100, h = 0.05, v = 1, w = 0.5, allowance = 1.8e-3;
  const double ut = v + 1.0 * w, ur = (2 * 1.4 / 2.4) * w;
  const double none = std::numeric_limits<double>::max();
  auto step = [&](double muS, double muR, double vn, double gap) {
    Rig rig = slidingSpinningPair(kn, -gap, muS, muR, 0, v, w, false);
    rig.velocity(1, {vn, 0, v}, {});
    return longestStepPastTouches(rig.list, rig.geom, rig.a, rig.W, 0, rig.history.state,
                                  rig.model.contact, allowance);
  };
  for (const double vn : {-0.5, -2.0}) {
    const double want = h / -vn + allowance / std::max(ut, ur);
    EXPECT_NEAR(step(0.5, 0.1, vn, h), want, 1e-12 * want) << "closing at " << vn;
  }
  const double rolling = h / 0.5 + allowance / ur;
  EXPECT_NEAR(step(0, 0.1, -0.5, h), rolling, 1e-12 * rolling) << "rolling friction alone";
  EXPECT_EQ(step(kInf, kInf, 0.5, h), none) << "parting";
  EXPECT_EQ(step(kInf, kInf, -0.5, -0.01), none) << "touching already: its onset is counted";
  EXPECT_EQ(step(0, 0, -0.5, h), none) << "frictionless";
}

TEST(Contacts, InfiniteSlidingFrictionNeverSlides) {
  Rig rig({1, 1.4});
  rig.model.contact = law(100, kInf, kInf);
  rig.place({{10, 10, 10}, {12.39, 10, 10}});
  rig.velocity(1, {0, 3, 0}, {});
  rig.rebuild();
  for (int n = 0; n < 2000; ++n) rig.evaluate(), rig.advance(1e-3);
  rig.evaluate();
  EXPECT_NEAR(rig.force(0).y, rig.model.contact.kt * 2000 * 3e-3, 1e-9);
  EXPECT_EQ(rig.state(0, 1).flags & ContactState::kSliding, 0);
}

TEST(Contacts, RollingTorqueOpposesRelativeSpinAndCapsAtMuRFnAij) {
  // Gear-like counter-rotation without slip: a_iΩ_i + a_jΩ_j = 0, so only the rolling spring acts.
  const double ai = 1, aj = 1.4, delta = 0.02, kn = 50, muR = 0.1, w = 2, dt = 1e-5;
  const double aij = 2 * ai * aj / (ai + aj);
  Rig rig({ai, aj});
  rig.model.contact = law(kn, 1.0, muR);
  rig.place({{10, 10, 10}, {10 + ai + aj - delta, 10, 10}});
  rig.velocity(0, {}, {0, 0, w});
  rig.velocity(1, {}, {0, 0, -w * ai / aj});
  rig.rebuild();
  const double kr = rig.model.contact.kr, fn = kn * delta;
  const double ur = aij * (w + w * ai / aj);  // |U_r| = a_ij |Ω_i − Ω_j|, along e_z × e_x = e_y
  for (int n = 0; n <= 400; ++n) {
    rig.evaluate();
    const double fr = std::min(kr * ur * n * dt, muR * fn);  // |F_r| = k_r |ψ| ≤ μ_r F_n
    const Vec3 ti = rig.torque(0);
    ASSERT_NEAR(ti.z, -aij * fr, 1e-11 * kn) << "step " << n << ": opposes Ω_i − Ω_j (+z)";
    expectVec(rig.torque(1), -1.0 * ti, 1e-11 * kn, "equal and opposite");
    expectVec(rig.force(0), {-fn, 0, 0}, 1e-11 * kn, "rolling adds no force");
    EXPECT_LT(norm(rig.state(0, 1).xi), 1e-12) << "no slip, no sliding stretch";
    rig.advance(dt);
  }
  EXPECT_TRUE(rig.state(0, 1).flags & ContactState::kRollingCapped);
  EXPECT_FALSE(rig.state(0, 1).flags & ContactState::kSliding);
}

TEST(Contacts, SpringsTurnWithAPairRotatingAsASolidBody) {
  // Load both springs, then turn the pair rigidly by 90° about z: no rolling stretch builds, the
  // stretches turn with the contact and keep their length (the formula's sliding slip is −δ Ω×n).
  const double delta = 0.02, dt = 1e-3;
  Rig rig({1, 1});
  rig.model.contact = law(100, kInf, kInf);
  const Vec3 c{10, 10, 10};
  const double halfGap = 0.5 * (2 - delta);
  rig.place({c - Vec3{halfGap, 0, 0}, c + Vec3{halfGap, 0, 0}});
  rig.rebuild();
  rig.velocity(0, {}, {0, 0, 1});  // load ψ along e_y (and ξ along −e_y)
  rig.evaluate();
  for (int n = 0; n < 10; ++n) rig.advance(dt);
  rig.evaluate();
  const ContactState loaded = rig.state(0, 1);
  ASSERT_GT(norm(loaded.psi), 1e-3);
  const double omega = 1, steps = 1000, angle = 0.5 * kPi;
  const double h = angle / steps / omega;
  for (int n = 1; n <= steps; ++n) {
    const double th = (n - 1) * h * omega;  // velocities at the current positions
    const Vec3 e{std::cos(th), std::sin(th), 0};
    // Rigid rotation: U = Ω × (r − c), Ω_i = Ω_j = Ω e_z.
    rig.velocity(0, cross(Vec3{0, 0, omega}, -halfGap * e), {0, 0, omega});
    rig.velocity(1, cross(Vec3{0, 0, omega}, halfGap * e), {0, 0, omega});
    rig.advance(h);
    const Vec3 next{std::cos(th + h * omega), std::sin(th + h * omega), 0};
    rig.place({c - halfGap * next, c + halfGap * next});
    rig.evaluate();
  }
  const ContactState s = rig.state(0, 1);
  const Vec3 n{0, 1, 0};  // the contact now points along e_y; e_y turned to −e_x
  expectVec(s.psi, Vec3{-1, 0, 0} * loaded.psi.y, 1e-9, "rolling stretch turned, same length");
  EXPECT_NEAR(dot(s.psi, n), 0, 1e-12);
  EXPECT_NEAR(dot(s.xi, n), 0, 1e-12);
  // The sliding stretch turned too, and gained at most δ|Ω| t from the lever-arm formula.
  EXPECT_NEAR(norm(s.xi), norm(loaded.xi), delta * omega * angle + 1e-12);
}

TEST(Contacts, LfdemProjectsTheSlidingStretchAndLeavesTheRollingOne) {
  // A stretch with a normal part (the contact turned since it was loaded), n = e_x, no cap
  // (μ = ∞): ours turns it onto the tangent plane keeping its length; LF_DEM's convention
  // (projectSprings) drops the normal part of ξ, shortening it, and leaves ψ as it is.
  PairGeometry g;
  g.d = Vec3{1, 0, 0}, g.h = -0.01, g.rij = Vec3{-1.99, 0, 0};
  const Vec3 xi{3e-3, 4e-3, 0}, psi{0, 0, 2e-3};
  const Vec3 psiTilted{1e-3, 0, 2e-3};
  ContactLaw c = law(1e4, kInf, kInf);
  ContactState s;
  s.xi = xi, s.psi = psiTilted;
  c.constrain(g, 1, 1, s);
  expectVec(s.xi, Vec3{0, 5e-3, 0}, 1e-17, "rotate: in the plane, length 5e-3 kept");
  expectVec(s.psi, Vec3{0, 0, std::sqrt(5.0) * 1e-3}, 1e-17, "rotate: psi too");
  c.projectSprings = true;
  s.xi = xi, s.psi = psiTilted;
  c.constrain(g, 1, 1, s);
  expectVec(s.xi, Vec3{0, 4e-3, 0}, 1e-17, "project: the normal part dropped");
  expectVec(s.psi, psiTilted, 0, "project: psi left as it is");
  s.xi = Vec3{0, 4e-3, 0}, s.psi = psi;
  c.constrain(g, 1, 1, s);
  expectVec(s.xi, Vec3{0, 4e-3, 0}, 0, "in the plane already: unchanged");
}

TEST(Contacts, HistorySurvivesRebuildsAndLeesEdwardsWrapsAndClearsOnSeparation) {
  // A contact across the sheared y boundary at strain 1.3, with other particles around so that
  // rebuilding reorders the rows.
  Rig rig({1, 1.4, 1, 1.4, 1});
  rig.box = Box{12, 10, 12, 0};
  rig.box.shear(1.3);
  rig.model.contact = law(80, kInf, kInf);
  // j sits just above the top of the box: its primary image is at the bottom, shifted by −offset.
  const Vec3 ri{6, 9.2, 6}, rj{6.8, 11.4, 6.3};
  // Neighbours of both, placed in a different order the second time (rows reorder).
  const std::vector<Vec3> spots = {{4, 8, 6}, {8, 1, 7}, {6, 7, 3.5}};
  auto placeAll = [&](const Vec3& a, const Vec3& b, int turn) {
    std::vector<Vec3> r = {a, b};
    for (int k = 0; k < 3; ++k) r.push_back(spots[(k + turn) % 3]);
    rig.place(r);
  };
  placeAll(ri, rj, 0);
  rig.rebuild();
  rig.velocity(1, {0.3, 0, -0.2}, {0.5, 0, 1});
  for (int n = 0; n < 50; ++n) rig.evaluate(), rig.advance(1e-3);
  rig.evaluate();
  const ContactState before = rig.state(0, 1);
  const Vec3 f0 = rig.force(0), t0 = rig.torque(0);
  ASSERT_GT(norm(before.xi), 1e-4);
  ASSERT_GT(norm(before.psi), 1e-4);
  // Move the whole pair up by 0.5 (i stays inside, j's image wraps again) and the others around.
  placeAll(ri + Vec3{0, 0.5, 0}, rj + Vec3{0, 0.5, 0}, 1);
  rig.rebuild();
  rig.evaluate();
  const ContactState after = rig.state(0, 1);
  expectVec(after.xi, before.xi, 1e-14, "sliding stretch kept");
  expectVec(after.psi, before.psi, 1e-14, "rolling stretch kept");
  expectVec(rig.force(0), f0, 1e-12, "same force");
  expectVec(rig.torque(0), t0, 1e-12, "same torque");
  // Seen from j: the force and torque are its own, read through the mirror entry.
  expectVec(rig.force(1), -1.0 * f0, 1e-12, "force on j");
  // Separate, then touch again: a fresh contact starts with no stretch.
  placeAll(ri, rj + Vec3{0, 0.3, 0}, 0);
  rig.evaluate();
  EXPECT_EQ(rig.state(0, 1).flags, 0);
  EXPECT_EQ(norm(rig.state(0, 1).xi), 0.0);
  placeAll(ri, rj, 0);
  rig.evaluate();
  EXPECT_TRUE(rig.state(0, 1).flags & ContactState::kActive);
  EXPECT_EQ(norm(rig.state(0, 1).psi), 0.0);
}

TEST(Contacts, TheStagesContactsDropPartedSpringsAndStartNewOnes) {
  // Three pairs, far apart: (0, 1) touches at the start and at the stage, (2, 3) touches at the
  // start only, (4, 5) at the stage only. Loaded springs at the start; the stage moves the
  // spheres. The final advance's contacts: (0, 1) keeps its start springs (not the stage's
  // constrained ones), (2, 3) none, (4, 5) a zero one, active, only with adoptNew.
  for (const bool adoptNew : {false, true}) {
    Rig rig({1, 1, 1.4, 1, 1, 1.4});
    rig.model.contact = law(80, 1, 1);
    const std::vector<Vec3> start = {{3, 3, 3},     {4.95, 3, 3}, {3, 10, 3},
                                     {5.35, 10, 3}, {3, 16, 3},   {5.5, 16, 3}};
    rig.place(start);
    rig.rebuild();
    rig.velocity(0, {0, 0.4, 0.1}, {0.3, 0, 0});
    rig.velocity(2, {0, 0.2, -0.3}, {0, 0.5, 0});
    for (int n = 0; n < 20; ++n) rig.evaluate(), rig.advance(1e-3);
    rig.evaluate();
    const ContactState s01 = rig.state(0, 1), s23 = rig.state(2, 3);
    ASSERT_GT(norm(s01.xi), 1e-3);
    ASSERT_GT(norm(s23.xi), 1e-3);
    ASSERT_EQ(rig.state(4, 5).flags, 0);
    ContactStates live("live", rig.history.state.extent(0));
    Kokkos::deep_copy(live, rig.history.state);
    std::vector<Vec3> stage = start;
    stage[1] = {4.96, 3.05, 3};  // still touching, turned
    stage[3] = {5.45, 10, 3};    // parted
    stage[5] = {5.35, 16, 3};    // touching
    rig.place(stage);
    rig.evaluate();
    ASSERT_TRUE(rig.state(4, 5).flags & ContactState::kActive);
    contactsOfTheStage(rig.list, live, rig.history.state, adoptNew);
    expectVec(rig.state(0, 1).xi, s01.xi, 0, "the start's spring, as it was");
    expectVec(rig.state(0, 1).psi, s01.psi, 0, "the start's rolling spring, as it was");
    EXPECT_EQ(rig.state(0, 1).flags, s01.flags);
    EXPECT_EQ(rig.state(2, 3).flags, 0) << "parted at the stage";
    EXPECT_EQ(norm(rig.state(2, 3).xi), 0.0);
    EXPECT_EQ(bool(rig.state(4, 5).flags & ContactState::kActive), adoptNew);
    EXPECT_EQ(norm(rig.state(4, 5).xi), 0.0);
    EXPECT_EQ(norm(rig.state(4, 5).psi), 0.0);
  }
}

TEST(Contacts, WithoutFrictionOnlyTheNormalSpringActs) {
  // Random spheres, inflated by 8% so that many overlap, driven with random velocities:
  // μ_s = μ_r = 0 leaves exactly the normal springs, Σ −k_n δ n, computed here independently.
  const test::HostSystem sys = test::randomSystem(80, 0.3, 0.4, 11);
  Rig rig(std::vector<double>(80, 1.0));
  rig.box = sys.box;
  Kokkos::deep_copy(rig.x, sys.x);
  {
    auto ha = Kokkos::create_mirror_view_and_copy(HostSpace(), sys.radius);
    for (int i = 0; i < 80; ++i) ha(i) *= 1.08;
    Kokkos::deep_copy(rig.a, ha);
  }
  rig.model.contact = law(40, 0, 0);
  rig.rebuild();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 80; ++i) rig.velocity(i, {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)});
  for (int n = 0; n < 20; ++n) rig.evaluate(), rig.advance(1e-3);
  rig.evaluate();
  auto hx = Kokkos::create_mirror_view_and_copy(HostSpace(), rig.x);
  auto ha = Kokkos::create_mirror_view_and_copy(HostSpace(), rig.a);
  int contacts = 0;
  for (int i = 0; i < 80; ++i) {
    Vec3 want;
    for (int j = 0; j < 80; ++j) {
      if (j == i) continue;
      const Vec3 r = rig.box.separation(Vec3{hx(i, 0), hx(i, 1), hx(i, 2)},
                                        Vec3{hx(j, 0), hx(j, 1), hx(j, 2)});
      const double overlap = ha(i) + ha(j) - norm(r);
      if (overlap > 0) want += (40 * overlap / norm(r)) * r, ++contacts;
    }
    expectVec(rig.force(i), want, 1e-12, "normal springs only");
    expectVec(rig.torque(i), {}, 0.0, "no torque");
  }
  EXPECT_GT(contacts, 20);
}

TEST(Contacts, LeesEdwardsJumpEntersTheSlip) {
  // Under shear with W = 0, a touching pair one above the other slips by the affine flow:
  // U_t = γ̇ ((a_i + a_j)/2 − δ) e_x (relative flow γ̇|r_ij| e_x minus the spins Ω∞ = −γ̇/2 e_z).
  // Across the sheared y boundary the same pair must slip the same way.
  const double rate = 0.7, delta = 0.03, ai = 1, aj = 1.4;
  Box box{10, 10, 10, 0};
  box.shear(2.4);
  auto slipOf = [&](const Vec3& ri, const Vec3& rjUnwrapped) {
    PairGeometry g;
    g.rij = box.separation(ri, box.wrap(rjUnwrapped));
    g.d = g.rij * (-1 / norm(g.rij));
    g.h = norm(g.rij) - ai - aj;
    Vec3 ut, ur;
    contactVelocities(g, ai, aj, {}, {}, {}, {}, rate, ut, ur);
    EXPECT_EQ(norm(ur), 0.0) << "both spin at Ω∞";
    return ut;
  };
  const double gap = ai + aj - delta;
  const Vec3 inside = slipOf({5, 4, 5}, {5, 4 + gap, 5});
  const Vec3 across = slipOf({5, 9, 5}, {5, 9 + gap, 5});
  expectVec(inside, {rate * (0.5 * (ai + aj) - delta), 0, 0}, 1e-12, "analytic slip");
  expectVec(across, inside, 1e-12, "the same across the boundary");
}

namespace {
/// Particles at the given centres (radius 1); contacts where centres are < 2 apart.
ContactNetwork networkOf(const std::vector<Vec3>& r, int threshold) {
  Rig rig(std::vector<double>(r.size(), 1.0));
  rig.place(r);
  rig.rebuild();
  computePairGeometry(rig.box, rig.x, rig.a, rig.list, rig.geom);
  return contactNetwork(rig.list, rig.geom, static_cast<int>(r.size()), threshold);
}
}  // namespace

TEST(Rattlers, PruningOnHandBuiltNetworks) {
  const double s = 1.98;  // touching distance with overlap 0.02
  // A tetrahedron (3 contacts each) with one particle hanging on one corner.
  const Vec3 c{10, 10, 10};
  const std::vector<Vec3> tetra = {
      c, c + Vec3{s, 0, 0}, c + Vec3{0.5 * s, 0.5 * std::sqrt(3.0) * s, 0},
      c + Vec3{0.5 * s, s / (2 * std::sqrt(3.0)), std::sqrt(2.0 / 3) * s}, c - Vec3{s, 0, 0}};
  ContactNetwork net = networkOf(tetra, 2);
  EXPECT_EQ(net.contacts, 7);
  EXPECT_EQ(net.nonRattlers, 4);
  EXPECT_DOUBLE_EQ(net.Z, 3.0);
  net = networkOf(tetra, 4);  // nobody has 4 contacts
  EXPECT_EQ(net.nonRattlers, 0);
  EXPECT_EQ(net.Z, 0.0);
  // A chain of 6: threshold 2 peels it from the ends until nothing is left (iterated pruning).
  std::vector<Vec3> chain;
  for (int k = 0; k < 6; ++k) chain.push_back(Vec3{4 + k * s, 10, 10});
  net = networkOf(chain, 2);
  EXPECT_EQ(net.contacts, 5);
  EXPECT_EQ(net.nonRattlers, 0);
  // A ring of 6 is stable at threshold 2: Z = 2.
  std::vector<Vec3> ring;
  const double R = s;  // hexagon side = circumradius
  for (int k = 0; k < 6; ++k)
    ring.push_back(c + R * Vec3{std::cos(k * kPi / 3), std::sin(k * kPi / 3), 0});
  net = networkOf(ring, 2);
  EXPECT_EQ(net.nonRattlers, 6);
  EXPECT_DOUBLE_EQ(net.Z, 2.0);
}

TEST(PairDriver, AddsEveryTermIntoTheRightHandSideAndGivesEachVirial) {
  // A touching, loaded frictional pair with the repulsion on: addPairForces adds F_R + F_C
  // (and T_C) to b, or writes them (`set`), and its virials are each term's
  // −sym(r_ij ⊗ F_i) over the pair (½ from each end: r_ji ⊗ F_j = r_ij ⊗ F_i).
  Rig rig({1, 1.4});
  rig.model.contact = law(100, kInf, kInf);
  rig.model.repulsion.F0 = 0.7, rig.model.repulsion.debyeLength = 0.05;
  rig.place({{10, 10, 10}, {11.2, 11.8, 10.5}});
  rig.rebuild();
  rig.velocity(1, {0.2, -0.1, 0.4}, {0.3, 0.1, -0.2});
  for (int n = 0; n < 20; ++n) rig.evaluate(), rig.advance(1e-3);
  rig.evaluate();
  const Vec3 rij{-1.2, -1.8, -0.5};  // r_i − r_j
  const Vec3 fR = rig.repulsionOn(0), fC = rig.force(0), tC = rig.torque(0);
  ASSERT_GT(norm(fR), 0.1);
  ASSERT_GT(norm(tC), 0.0);
  View2<double> b("b", 12, 2);
  Kokkos::deep_copy(b, 1.0);
  const PairVirials v =
      addPairForces(rig.model, rig.a, rig.list, rig.geom, rig.history, b, 1, false);
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), b);
  const Vec3 added{h(0, 1), h(1, 1), h(2, 1)}, turned{h(3, 1), h(4, 1), h(5, 1)};
  expectVec(added, Vec3{1, 1, 1} + fR + fC, 1e-12, "added force");
  expectVec(turned, Vec3{1, 1, 1} + tC, 1e-12, "added torque");
  EXPECT_EQ(h(0, 0), 1.0) << "other columns untouched";
  addPairForces(rig.model, rig.a, rig.list, rig.geom, rig.history, b, 1, true);
  h = Kokkos::create_mirror_view_and_copy(HostSpace(), b);
  expectVec(Vec3{h(0, 1), h(1, 1), h(2, 1)}, fR + fC, 1e-12, "written force");
  expectVec(Vec3{h(3, 1), h(4, 1), h(5, 1)}, tC, 1e-12, "written torque");
  const Sym3 wantR = symOuter(rij, fR) * -1.0, wantC = symOuter(rij, fC) * -1.0;
  const Sym3 gotR = v.term[kRepulsionTerm], gotC = v.term[kContactTerm];
  const double tolR = 1e-12 * norm(fR), tolC = 1e-12 * norm(fC);
  const double gotTerms[2][6] = {{gotR.xx, gotR.yy, gotR.zz, gotR.xy, gotR.xz, gotR.yz},
                                 {gotC.xx, gotC.yy, gotC.zz, gotC.xy, gotC.xz, gotC.yz}};
  const double wantTerms[2][6] = {{wantR.xx, wantR.yy, wantR.zz, wantR.xy, wantR.xz, wantR.yz},
                                  {wantC.xx, wantC.yy, wantC.zz, wantC.xy, wantC.xz, wantC.yz}};
  for (int q = 0; q < 6; ++q) {
    EXPECT_NEAR(gotTerms[0][q], wantTerms[0][q], tolR) << "repulsion " << kSym3Components[q];
    EXPECT_NEAR(gotTerms[1][q], wantTerms[1][q], tolC) << "contact " << kSym3Components[q];
  }
}

TEST(Contacts, ContactStressIsTheForceDipoleOfNormalAndSlidingForces) {
  // One loaded frictional pair at rest (γ̇ = 0, W = 0: no hydrodynamic stress):
  // Σ_contact = −sym(r_ij ⊗ F_i), F_i = −k_n δ n + k_t ξ.
  Rig rig({1, 1.4});
  rig.model.contact = law(100, kInf, kInf);
  rig.place({{10, 10, 10}, {11.2, 11.8, 10.5}});
  rig.rebuild();
  rig.velocity(1, {0.2, -0.1, 0.4}, {0.3, 0.1, -0.2});
  for (int n = 0; n < 20; ++n) rig.evaluate(), rig.advance(1e-3);
  rig.evaluate();
  rig.velocity(1, {}, {});
  HydroStressSum sum;
  sum.radius = rig.a, sum.list = rig.list, sum.geom = rig.geom, sum.W = rig.W, sum.rate = 0;
  ResistanceOperator op;
  op.radius = rig.a, op.list = rig.list;
  op.update(rig.geom, 0.5, 1e-3);
  sum.lub = op.pairs;
  const StressParts s = computeStress(sum, &rig.virials);
  const Vec3 fi = rig.force(0);
  ASSERT_GT(norm(tangential(fi, Vec3{1.2, 1.8, 0.5} * (1 / norm(Vec3{1.2, 1.8, 0.5})))), 0.1);
  const Sym3 want = symOuter(Vec3{-1.2, -1.8, -0.5}, fi) * -1.0;  // r_ij = r_i − r_j
  EXPECT_NEAR(s.part[kContact].xy, want.xy, 1e-12);
  EXPECT_NEAR(s.part[kContact].xx, want.xx, 1e-12);
  EXPECT_NEAR(s.part[kContact].yz, want.yz, 1e-12);
  EXPECT_NEAR(s.part[kContact].xz, want.xz, 1e-12);
  EXPECT_EQ(s.part[kHydro].xy, 0.0);
}
