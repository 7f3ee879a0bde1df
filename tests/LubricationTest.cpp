// SPDX-License-Identifier: BSD-3-Clause
// Pair lubrication against Reynolds, Jeffrey–Onishi (1984) and Jeffrey (1992).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "physics/Lubrication.hpp"

using namespace shearjam;
using R = Resistance;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kEta = 0.37;  // any viscosity: 6πη enters as a parameter
constexpr double kSixPiEta = 6 * kPi * kEta;

struct Rows {
  PairResistance i, j;  // row of i (d: i → j) and row of j (d: j → i)
};
Rows rows(double ai, double aj, const Vec3& d, double h, double delta = 1e-20) {
  return {pairResistance(ai, aj, d, h, kSixPiEta, 0.5, delta),
          pairResistance(aj, ai, -d, h, kSixPiEta, 0.5, delta)};
}
struct Gen {
  Vec3 Ui, Wi, Uj, Wj;
};
// Lubrication force/torque on i and on j (minus the resistance rows).
void forces(const Rows& r, const Gen& v, Vec3& Fi, Vec3& Ti, Vec3& Fj, Vec3& Tj) {
  r.i.apply(v.Ui - v.Uj, v.Wi, v.Wj, Fi, Ti);
  r.j.apply(v.Uj - v.Ui, v.Wj, v.Wi, Fj, Tj);
  Fi = -Fi, Ti = -Ti, Fj = -Fj, Tj = -Tj;
}
Vec3 randomVec(std::mt19937_64& g) {
  std::normal_distribution<double> n;
  return {n(g), n(g), n(g)};
}
Vec3 unit(Vec3 v) {
  return v * (1 / norm(v));
}
void expectNear(const Vec3& a, const Vec3& b, double tol, const char* what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}
}  // namespace

TEST(Lubrication, TableMatchesEqualSphereValues) {
  // Jeffrey & Onishi's equal-sphere leading terms (Kim & Karrila, Microhydrodynamics, ch. 11).
  const struct {
    R f;
    double v;
  } known[] = {{R::XA_inv, 1.0 / 4},    {R::XA_log, 9.0 / 40},   {R::YA_log, 1.0 / 6},
               {R::YB_log, -1.0 / 4},   {R::YC11_log, 1.0 / 5},  {R::YC12_log, 1.0 / 20},
               {R::XG_inv, 3.0 / 8},    {R::YG_log, 1.0 / 8},    {R::YH11_log, 1.0 / 40},
               {R::YH12_log, 1.0 / 10}, {R::XM11_inv, 3.0 / 20}, {R::XM12_inv, 3.0 / 20},
               {R::YM11_log, 3.0 / 25}, {R::YM12_log, 3.0 / 100}};
  for (const auto& k : known) EXPECT_NEAR(resistanceCoefficient(k.f, 1.0), k.v, 1e-15);
  // One unequal value worked by hand from the docs/model.md coefficients: X^A_11 at λ = 2: 8/27.
  EXPECT_NEAR(resistanceCoefficient(R::XA_inv, 2.0), 8.0 / 27, 1e-15);
  EXPECT_NEAR(resistanceCoefficient(R::YB_log, 2.0), -0.2 * 2 * 6 / 9, 1e-15);
}

TEST(Lubrication, ReynoldsSqueezeForEqualSpheres) {
  // F = (3/2)πη a² V/h for h ≪ a; next term (9/10)(h/a)ln(a/h) relative.
  const double a = 1.3, V = 0.7;
  for (double h : {1e-5, 1e-4}) {
    const Rows r = rows(a, a, Vec3{1, 0, 0}, h);
    Vec3 Fi, Ti, Fj, Tj;
    forces(r, Gen{{0, 0, 0}, {}, {-V, 0, 0}, {}}, Fi, Ti, Fj, Tj);  // j approaches i
    const double reynolds = 1.5 * kPi * kEta * a * a * V / h;
    EXPECT_NEAR(-Fi.x / reynolds, 1.0, 1.2 * (h / a) * std::log(a / h)) << h;
    EXPECT_LT(Fi.x, 0) << "i is pushed away from the approaching j";
  }
}

TEST(Lubrication, NetForceZeroAndTorqueBalanceForUnequalSpheres) {
  std::mt19937_64 g(7);
  for (double lam : {0.4, 1.0, 1.4, 3.0}) {
    const double ai = 1.1, aj = lam * ai;
    const Vec3 d = unit(randomVec(g));
    const Rows r = rows(ai, aj, d, 0.013);
    const Gen v{randomVec(g), randomVec(g), randomVec(g), randomVec(g)};
    Vec3 Fi, Ti, Fj, Tj;
    forces(r, v, Fi, Ti, Fj, Tj);
    const double scale = norm(Fi) + norm(Ti);
    expectNear(Fi + Fj, Vec3{}, 1e-12 * scale, "F_ij = -F_ji");
    // Gap-fluid angular momentum: torques about the contact point cancel.
    expectNear(Ti + Tj - (ai + aj) * cross(d, Fi), Vec3{}, 1e-12 * scale, "torque balance");
  }
}

TEST(Lubrication, RigidBodyMotionFeelsNoLubrication) {
  std::mt19937_64 g(3);
  for (double lam : {0.5, 1.0, 2.2}) {
    const double ai = 1.0, aj = lam, h = 0.02;
    const Vec3 d = unit(randomVec(g));
    const Vec3 xi{0.3, -0.2, 0.5}, xj = xi + (ai + aj + h) * d;
    const Vec3 U = randomVec(g), W = randomVec(g);
    const Rows r = rows(ai, aj, d, h);
    Vec3 Fi, Ti, Fj, Tj;
    forces(r, Gen{U + cross(W, xi), W, U + cross(W, xj), W}, Fi, Ti, Fj, Tj);
    const double scale = r.i.XA;
    // The normal part vanishes exactly; tangential terms to O(h) from the lever arm a_i+a_j+h.
    for (const Vec3& v : {Fi, Ti, Fj, Tj}) EXPECT_LT(norm(v), 1e-2 * scale);
  }
}

TEST(Lubrication, PairBlockIsPositiveSemidefinite) {
  std::mt19937_64 g(5);
  for (double lam : {0.3, 1.0, 1.4, 4.0})
    for (double h : {-0.01, 1e-4, 0.05, 0.3}) {
      const double ai = 1.0, aj = lam;
      const Vec3 d = unit(randomVec(g));
      const Rows r = rows(ai, aj, d, h, 1e-3);
      for (int trial = 0; trial < 50; ++trial) {
        const Gen v{randomVec(g), randomVec(g), randomVec(g), randomVec(g)};
        Vec3 Fi, Ti, Fj, Tj;
        forces(r, v, Fi, Ti, Fj, Tj);
        const double power = -(dot(Fi, v.Ui) + dot(Ti, v.Wi) + dot(Fj, v.Uj) + dot(Tj, v.Wj));
        EXPECT_GE(power, -1e-12) << "lambda " << lam << " h " << h;
      }
    }
}

// The E∞ forcing and the stresslets follow from the A, B, C blocks (forcing = −R·V∞, stresslet
// = force dipole). Check them against Jeffrey's independent G, H, M coefficients, summed over
// both spheres with the symmetry rules f_αβ(λ) = ±f_{3−α,3−β}(1/λ) (docs/model.md).
namespace {
struct Affine {
  Vec3 Fi;  // lubrication force on i when both move affinely with strain E
  Sym3 S;   // pair stresslet −sym(r_ij ⊗ F_i)
};
Affine affine(double ai, double aj, const Vec3& d, double h, const Vec3& Ed /* E·d */) {
  const Rows r = rows(ai, aj, d, h);
  const double sep = ai + aj + h;
  const Vec3 rij = -sep * d;
  Vec3 f, t;
  r.i.apply(Ed * (-sep), Vec3{}, Vec3{}, f, t);  // ΔU∞ = E·(r_i − r_j)
  return {-f, symOuter(rij, f)};
}
}  // namespace

TEST(Lubrication, ForcingAndStressletsMatchJeffrey) {
  const double ai = 1.0, h = 1e-9;  // ξ ~ 1e-9: log terms are 1e-8 of the 1/ξ ones
  for (double lam : {0.5, 1.0, 1.4, 2.5}) {
    const double aj = lam * ai, e = 2 * h / (ai + aj), lg = std::log(1 / e);
    const Vec3 d{0, 1, 0}, t{1, 0, 0};
    // Squeeze: E = dd − I/3 (d·E·d = 2/3). Force X^G, stresslet X^M (1/ξ terms).
    {
      const Affine s = affine(ai, aj, d, h, d * (2.0 / 3));
      const double xg = 4 * kPi * kEta *
                        (ai * ai * resistanceCoefficient(R::XG_inv, lam) +
                         aj * aj * resistanceCoefficient(R::XG_inv, 1 / lam)) /
                        e;
      EXPECT_NEAR(s.Fi.y / (xg * 2.0 / 3), 1.0, 1e-6) << "X^G, lambda " << lam;
      const double xm =
          (20.0 / 3) * kPi * kEta *
          (ai * ai * ai *
               (resistanceCoefficient(R::XM11_inv, lam) + resistanceCoefficient(R::XM12_inv, lam)) +
           aj * aj * aj *
               (resistanceCoefficient(R::XM11_inv, 1 / lam) +
                resistanceCoefficient(R::XM12_inv, 1 / lam))) /
          e;
      // X^M d⁽⁰⁾:E = (3/2)(dd − I/3)(d·E·d): its yy−xx component is (3/2)(2/3) = 1.
      EXPECT_NEAR((s.S.yy - s.S.xx) / xm, 1.0, 1e-6) << "X^M, lambda " << lam;
    }
    // Tangential strain E = sym(d t): E·d = t/2. Force Y^G, stresslet Y^M (log terms).
    {
      const Affine s = affine(ai, aj, d, h, t * 0.5);
      const double yg = 4 * kPi * kEta *
                        (ai * ai * resistanceCoefficient(R::YG_log, lam) +
                         aj * aj * resistanceCoefficient(R::YG_log, 1 / lam)) *
                        lg;
      EXPECT_NEAR(s.Fi.x / yg, 1.0, 1e-6) << "Y^G, lambda " << lam;
      const double ym =
          (20.0 / 3) * kPi * kEta *
          (ai * ai * ai *
               (resistanceCoefficient(R::YM11_log, lam) + resistanceCoefficient(R::YM12_log, lam)) +
           aj * aj * aj *
               (resistanceCoefficient(R::YM11_log, 1 / lam) +
                resistanceCoefficient(R::YM12_log, 1 / lam))) *
          lg;
      EXPECT_NEAR(s.S.xy / (ym * 0.5), 1.0, 1e-6) << "Y^M, lambda " << lam;
    }
    // Rotation of i about z (⊥ d): stresslet −(H_11 + H_21)·Ω, Y^H (log terms).
    {
      const Rows r = rows(ai, aj, d, h);
      const Vec3 w{0, 0, 1};
      Vec3 f, tq;
      r.i.apply(Vec3{}, w, Vec3{}, f, tq);
      const Sym3 S = symOuter(-(ai + aj + h) * d, f);  // −sym(r ⊗ F^lub), F^lub = −f
      const double yh = 8 * kPi * kEta *
                        (ai * ai * ai * resistanceCoefficient(R::YH11_log, lam) +
                         aj * aj * aj * resistanceCoefficient(R::YH12_log, 1 / lam)) *
                        lg;
      // H·Ω = Y^H · 2 sym(d ⊗ (Ω×d)); Ω×d = z × y = −x.
      const Sym3 expect = symOuter(d, cross(w, d)) * (-2 * yh);
      EXPECT_NEAR(S.xy / expect.xy, 1.0, 1e-6) << "Y^H, lambda " << lam;
    }
  }
}
