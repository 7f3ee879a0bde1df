// SPDX-License-Identifier: BSD-3-Clause
// The pair lubrication stresslet, both routes (kernels/observables/Stress.hpp), against Jeffrey's
// (1992) near-field G, H, M functions with their 1/ξ and log(1/ξ) terms, summed over both spheres.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "neighbors/NeighborList.hpp"
#include "neighbors/PairGeometry.hpp"
#include "observables/Stress.hpp"
#include "physics/Lubrication.hpp"
#include "physics/ResistanceOperator.hpp"

using namespace shearjam;
using R = Resistance;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kSixPiEta = 1;  // the code's units: 6πη0 = 1
constexpr double kFourPiEta = kSixPiEta * 2 / 3, kEightPiEta = kSixPiEta * 4 / 3;
constexpr double kTwentyThirdsPiEta = kSixPiEta * 10 / 9;  // (20/3)πη

double g(R f, double lam) {
  return resistanceCoefficient(f, lam);
}

/// Jeffrey's pair sums, sphere 1 of radius a1, λ = a2/a1, L = log(1/ξ):
/// 4πη Σ_α a_α² X^G_11, 4πη Σ a_α² Y^G_11, 8πη (a1³ Y^H_11 + a2³ Y^H_21), (20/3)πη Σ a_α³
/// (X^M_11 + X^M_12), (20/3)πη Σ a_α³ (Y^M_11 + Y^M_12); α = 2 with λ → 1/λ.
struct Jeffrey {
  double XG, YG, YH, XM, YM;
};
Jeffrey jeffrey(double a1, double lam, double xi) {
  const double a2 = lam * a1, inv = 1 / xi, L = std::log(inv);
  const auto both = [&](double scale, int power, auto f) {
    return scale * (std::pow(a1, power) * f(lam) + std::pow(a2, power) * f(1 / lam));
  };
  return {
      both(kFourPiEta, 2, [&](double l) { return g(R::XG_inv, l) * inv + g(R::XG_log, l) * L; }),
      both(kFourPiEta, 2, [&](double l) { return g(R::YG_log, l) * L; }),
      kEightPiEta * (a1 * a1 * a1 * g(R::YH11_log, lam) + a2 * a2 * a2 * g(R::YH12_log, 1 / lam)) *
          L,
      both(kTwentyThirdsPiEta, 3,
           [&](double l) {
             return (g(R::XM11_inv, l) + g(R::XM12_inv, l)) * inv +
                    (g(R::XM11_log, l) + g(R::XM12_log, l)) * L;
           }),
      both(kTwentyThirdsPiEta, 3,
           [&](double l) { return (g(R::YM11_log, l) + g(R::YM12_log, l)) * L; }),
  };
}

/// Two spheres, i of radius 1 and j of radius λ, at gap ξ(1+λ)/2 along d; the hydrodynamic
/// pair stresslet (Einstein terms removed) of one mode: translation U_i, rotation Ω_i, or
/// affine shear at rate γ̇ (W = 0).
struct Pair {
  double lam, xi;
  Vec3 d;
  StressletRoute route;

  Sym3 stress(const Vec3& Ui, const Vec3& Wi, double rate) const {
    const double ai = 1, aj = lam, h = xi * (ai + aj) / 2;
    Positions x("pair::x", 2);
    View1<double> a("pair::a", 2);
    View2<double> W("pair::W", 12, 1);
    auto hx = Kokkos::create_mirror_view(x);
    auto ha = Kokkos::create_mirror_view(a);
    auto hw = Kokkos::create_mirror_view(W);
    const Vec3 c{20, 20, 20}, cj = c + d * (ai + aj + h);
    hx(0, 0) = c.x, hx(0, 1) = c.y, hx(0, 2) = c.z;
    hx(1, 0) = cj.x, hx(1, 1) = cj.y, hx(1, 2) = cj.z;
    ha(0) = ai, ha(1) = aj;
    for (int q = 0; q < 12; ++q) hw(q, 0) = 0;
    hw(0, 0) = Ui.x, hw(1, 0) = Ui.y, hw(2, 0) = Ui.z;
    hw(3, 0) = Wi.x, hw(4, 0) = Wi.y, hw(5, 0) = Wi.z;
    Kokkos::deep_copy(x, hx), Kokkos::deep_copy(a, ha), Kokkos::deep_copy(W, hw);
    const Box box{40, 40, 40, 0};
    NeighborList list;
    PairGeometries geom;
    buildNeighborList(box, x, a, 1.0, 0.1, list);
    computePairGeometry(box, x, a, list, geom);
    ResistanceOperator op;
    op.radius = a, op.list = list, op.sixPiEta = kSixPiEta;
    op.update(geom, 1.0, 0);  // ξ_max = 1, no regularization: the bare functions
    HydroStressSum sum;
    sum.radius = a, sum.list = list, sum.geom = geom, sum.lub = op.pairs, sum.W = W;
    sum.rate = rate, sum.sixPiEta = kSixPiEta, sum.route = route;
    Sym3 s = computeStress(sum).part[kHydro];
    s.xy -= kTwentyThirdsPiEta * (ai * ai * ai + aj * aj * aj) * 0.5 * rate;  // Einstein
    return s;
  }
};

/// The five modes' stresslets divided by Jeffrey's (each mode's sign and tensor form applied).
struct Ratios {
  double XG, YG, YH, XM, YM;
};
Ratios ratios(double lam, double xi, StressletRoute route) {
  const Jeffrey J = jeffrey(1, lam, xi);
  const Vec3 ey{0, 1, 0}, diag{std::sqrt(0.5), std::sqrt(0.5), 0};
  const Pair along{lam, xi, ey, route}, diagonal{lam, xi, diag, route};
  Ratios r;
  // Squeeze U_i = d: X^G (dd − I/3)(d·U) opposes the approach, yy − xx = −X^G.
  Sym3 s = along.stress(ey, {}, 0);
  r.XG = (s.yy - s.xx) / -J.XG;
  // Shear U_i = e_x ⊥ d: Y^G (d_i U_j + d_j U_i), xy = −Y^G.
  r.YG = along.stress({1, 0, 0}, {}, 0).xy / -J.YG;
  // Rotation Ω_i = e_z: the stresslet −2 Y^H sym(d ⊗ (Ω×d)), Ω×d = −e_x: xy = +Y^H.
  r.YH = along.stress({}, {0, 0, 1}, 0).xy / J.YH;
  // Affine shear γ̇ = 1 along d = (e_x + e_y)/√2: E·d = d/2, X^M (3/2)(dd − I/3)(1/2), xy = 3/8.
  r.XM = diagonal.stress({}, {}, 1).xy / (J.XM * 3 / 8);
  // Along d = e_y: E·d = e_x/2 ⊥ d, Y^M d⁽¹⁾:E, xy = 1/2.
  r.YM = along.stress({}, {}, 1).xy / (J.YM / 2);
  return r;
}
}  // namespace

// Round-off: the gap h = ξ(1 + λ)/2 comes from centres near 20a, so it carries ~20ε/ξ.
constexpr double kTol = 1e-10;

TEST(Stresslet, ResistanceRouteIsJeffreysNearFieldForms) {
  for (double lam : {0.5, 1.0, 1.4, 2.5})
    for (double xi : {1e-3, 1e-2, 0.1, 0.5}) {
      const Ratios r = ratios(lam, xi, StressletRoute::Resistance);
      for (double v : {r.XG, r.YG, r.YH, r.XM, r.YM})
        EXPECT_NEAR(v, 1.0, kTol) << "lambda " << lam << " xi " << xi;
    }
}

TEST(Stresslet, DipoleRouteCarriesTheCentreDistanceAsLever) {
  // The dipole's singular coefficients are Jeffrey's, including the log terms of X^G and X^M;
  // its lever is |r_ij| = (a_i + a_j)(1 + ξ/2), once for U and Ω, twice for E∞ (E∞·r_ij).
  // Under E∞ ⊥ d (Y^M) it also feels the pair's rigid rotation Ω∞, which the truncated Y^A,
  // Y^B cancel only at contact: relative velocity ∝ a_i + a_j + 2h, a factor (1 + ξ).
  std::printf("lambda xi | dipole/resistance: XG YG YH XM YM\n");
  for (double lam : {1.0, 1.4})
    for (double xi : {1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3, 0.5}) {
      const Ratios r = ratios(lam, xi, StressletRoute::Dipole);
      const double lever = 1 + xi / 2;
      std::printf("%.1f %.0e | %.6f %.6f %.6f %.6f %.6f\n", lam, xi, r.XG, r.YG, r.YH, r.XM, r.YM);
      for (double v : {r.XG, r.YG, r.YH})
        EXPECT_NEAR(v, lever, kTol) << "lambda " << lam << " xi " << xi;
      EXPECT_NEAR(r.XM, lever * lever, kTol) << "lambda " << lam << " xi " << xi;
      EXPECT_NEAR(r.YM, lever * (1 + xi), kTol) << "lambda " << lam << " xi " << xi;
    }
}
