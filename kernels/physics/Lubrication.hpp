// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Lubrication.hpp
/// Pairwise lubrication: leading singular Jeffrey–Onishi (1984) / Jeffrey (1992) resistance terms
/// for unequal spheres, regularized 1/ξ → 1/(ξ+δ), log(1/ξ) → log(1/(ξ+δ)), held at their ξ = 0
/// value in contact, zero beyond ξ_max. ξ = 2h/(a_i+a_j), λ = a_j/a_i, d = unit vector i → j.
///
/// Scaling: every coefficient here is in "sphere-α scaling": the row-α functions multiply
/// 6πη a_α (A), 4πη a_α² (B, G), 8πη a_α³ (C, H), (20/3)πη a_α³ (M). Jeffrey & Onishi scale the
/// αβ block by (a_α + a_β) instead; the two differ by powers of (1+λ)/2 for α ≠ β.
#include "core/Vec3.hpp"

namespace shearjam {

/// Singular coefficients g(λ) = scale · Σ_k c_k λ^k / (1+λ)^q (Jeffrey & Onishi 1984, Jeffrey
/// 1992). The G, H, M rows enter no force: the tests check the stresslets against them.
enum class Resistance {
  XA_inv,    ///< X^A_11, 1/ξ:      2λ²/(1+λ)³                 (JO 3.19)
  XA_log,    ///< X^A_11, log(1/ξ): λ(1+7λ+λ²)/(5(1+λ)³)       (JO 3.19)
  YA_log,    ///< Y^A_11, log:      (4/15) λ(2+λ+2λ²)/(1+λ)³   (JO 4.16)
  YB_log,    ///< Y^B_11, log:      −(1/5) λ(4+λ)/(1+λ)²       (JO 5.6)
  YC11_log,  ///< Y^C_11, log:      (2/5) λ/(1+λ)              (JO 7.10)
  YC12_log,  ///< Y^C_12, log:      (1/10) λ²/(1+λ)  [JO: (4/5)λ²/(1+λ)⁴ in (a1+a2)³ scaling]
  XG_inv,    ///< X^G_11, 1/ξ:      3λ²/(1+λ)³                 (J 19b)
  YG_log,    ///< Y^G_11, log:      (1/10) λ(4−λ+7λ²)/(1+λ)³   (J 27b)
  YH11_log,  ///< Y^H_11, log:      (1/10) λ(2−λ)/(1+λ)²       (J 35b)
  YH12_log,  ///< Y^H_12, log:      (1/20) λ²(1+7λ)/(1+λ)²     (J 35b)
  XM11_inv,  ///< X^M_11, 1/ξ:      (6/5) λ²/(1+λ)³            (J 48b)
  XM12_inv,  ///< X^M_12, 1/ξ:      (6/5) λ³/(1+λ)³            (J 48b)
  YM11_log,  ///< Y^M_11, log:      (6/25) λ(1−λ+4λ²)/(1+λ)³   (J 64b)
  YM12_log,  ///< Y^M_12, log:      (3/50) λ²(7−10λ+7λ²)/(1+λ)³ (J 64b)
  XG_log,    ///< X^G_11, log:      (3/10) λ(1+12λ−4λ²)/(1+λ)³  (J 19b)
  XM11_log,  ///< X^M_11, log:      (3/25) λ(1+17λ−9λ²)/(1+λ)³  (J 48b)
  XM12_log,  ///< X^M_12, log:      (3/25) λ²(−4+17λ−4λ²)/(1+λ)³ (J 48b)
  count
};

/// One table, one evaluator: the coefficients above as (scale, c0..c4, q).
KOKKOS_INLINE_FUNCTION double resistanceCoefficient(Resistance f, double lambda) {
  struct Row {
    double scale, c[5];
    int q;
  };
  constexpr Row table[] = {
      {2.0, {0, 0, 1, 0, 0}, 3},         {0.2, {0, 1, 7, 1, 0}, 3},
      {4.0 / 15, {0, 2, 1, 2, 0}, 3},    {-0.2, {0, 4, 1, 0, 0}, 2},
      {0.4, {0, 1, 0, 0, 0}, 1},         {0.1, {0, 0, 1, 0, 0}, 1},
      {3.0, {0, 0, 1, 0, 0}, 3},         {0.1, {0, 4, -1, 7, 0}, 3},
      {0.1, {0, 2, -1, 0, 0}, 2},        {0.05, {0, 0, 1, 7, 0}, 2},
      {1.2, {0, 0, 1, 0, 0}, 3},         {1.2, {0, 0, 0, 1, 0}, 3},
      {6.0 / 25, {0, 1, -1, 4, 0}, 3},   {3.0 / 50, {0, 0, 7, -10, 7}, 3},
      {0.3, {0, 1, 12, -4, 0}, 3},       {3.0 / 25, {0, 1, 17, -9, 0}, 3},
      {3.0 / 25, {0, 0, -4, 17, -4}, 3},
  };
  const Row& r = table[static_cast<int>(f)];
  double poly = 0, pk = 1;
  for (int k = 0; k < 5; ++k, pk *= lambda) poly += r.c[k] * pk;
  double denom = 1;
  for (int k = 0; k < r.q; ++k) denom *= 1 + lambda;
  return r.scale * poly / denom;
}

/// The off-diagonal block R_ij of a pair: PairResistance without YC_ii, 8 doubles (a cache
/// line), which is all that the Gauss–Seidel sweeps and the factorization read.
/// [d]× (the cross-product matrix): [d]× v = d × v.
KOKKOS_INLINE_FUNCTION void crossProductMatrix(const Vec3& d, double dx[3][3]) {
  dx[0][0] = 0, dx[0][1] = -d.z, dx[0][2] = d.y;
  dx[1][0] = d.z, dx[1][1] = 0, dx[1][2] = -d.x;
  dx[2][0] = -d.y, dx[2][1] = d.x, dx[2][2] = 0;
}

struct PairCoupling {
  Vec3 d;  ///< unit vector from i to j
  double XA = 0, YA = 0, YBi = 0, YBj = 0, YCij = 0;

  /// Row i's response to the partner's motion alone, crossBlock·(U_j, Ω_j) = apply(−U_j, 0, Ω_j),
  /// without the Ω_i terms (the Gauss–Seidel sweeps' inner loop):
  ///   F = −[XA dd + YA (I−dd)]·U_j − YB_j Ω_j×d,  T = −YB_i U_j×d + YC_ij (I−dd)·Ω_j.
  KOKKOS_INLINE_FUNCTION void applyPartner(const Vec3& uj, const Vec3& wj, Vec3& f, Vec3& t) const {
    const double un = dot(uj, d);
    f = (YA - XA) * un * d - YA * uj - YBj * cross(wj, d);
    t = YBi * cross(d, uj) + YCij * tangential(wj, d);
  }

  /// The (i, j) block of R: row i's response to (U_j, Ω_j), i.e. apply(−U_j, 0, Ω_j).
  KOKKOS_INLINE_FUNCTION void crossBlock(double m[6][6]) const {
    const double e[3] = {d.x, d.y, d.z};
    double dx[3][3];
    crossProductMatrix(d, dx);
    for (int q = 0; q < 3; ++q)
      for (int s = 0; s < 3; ++s) {
        const double dd = e[q] * e[s], id = (q == s ? 1.0 : 0.0) - dd;
        m[q][s] = -(XA * dd + YA * id);  // F from U_j: −[XA dd + YA (I−dd)]
        m[q][s + 3] = YBj * dx[q][s];    // F from Ω_j: −YB_j Ω_j×d = YB_j [d]× Ω_j
        m[q + 3][s] = YBi * dx[q][s];    // T from U_j: −YB_i U_j×d = YB_i [d]× U_j
        m[q + 3][s + 3] = YCij * id;     // T from Ω_j: YC_ij (I−dd)
      }
  }
};

/// The lubrication resistance of one pair as seen from particle i (row i of the pair's 12×12
/// block), in physical units. With ΔU = U_i − U_j:
///   F_i^R =  [XA dd + YA (I−dd)]·ΔU − YB_i Ω_i×d − YB_j Ω_j×d
///   T_i^R =  YB_i ΔU×d + YC_ii (I−dd)·Ω_i + YC_ij (I−dd)·Ω_j
/// and the lubrication force/torque on i is −(F_i^R, T_i^R). These blocks annihilate rigid-body
/// motions of the pair (singular terms depend only on the gap kinematics).
struct PairResistance {
  Vec3 d;                     ///< unit vector from i to j
  double XA = 0, YA = 0;      ///< squeeze and shear [6πη a_i × (g/ξ + g log)]
  double YBi = 0, YBj = 0;    ///< translation–rotation coupling of i and of j [4πη a² g log]
  double YCii = 0, YCij = 0;  ///< rotation–rotation [8πη a_i³ g log]

  /// Row i applied to (ΔU, Ω_i, Ω_j): returns F in f, T in t.
  KOKKOS_INLINE_FUNCTION void apply(const Vec3& dU, const Vec3& wi, const Vec3& wj, Vec3& f,
                                    Vec3& t) const {
    const double un = dot(dU, d);
    f = XA * un * d + YA * tangential(dU, d) - YBi * cross(wi, d) - YBj * cross(wj, d);
    t = YBi * cross(dU, d) + YCii * tangential(wi, d) + YCij * tangential(wj, d);
  }

  /// Adds the pair's share of the (i, i) block of R: row i's response to its own (U_i, Ω_i).
  KOKKOS_INLINE_FUNCTION void addSelfBlock(double m[6][6]) const {
    const double e[3] = {d.x, d.y, d.z};
    double dx[3][3];
    crossProductMatrix(d, dx);
    for (int q = 0; q < 3; ++q)
      for (int s = 0; s < 3; ++s) {
        const double dd = e[q] * e[s], id = (q == s ? 1.0 : 0.0) - dd;
        m[q][s] += XA * dd + YA * id;   // F from U_i
        m[q][s + 3] += YBi * dx[q][s];  // F from Ω_i: −YB_i Ω×d = YB_i [d]× Ω
        m[q + 3][s] -= YBi * dx[q][s];  // T from U_i: YB_i U×d = −YB_i [d]× U
        m[q + 3][s + 3] += YCii * id;   // T from Ω_i
      }
  }

  /// False beyond ξ_max (every coefficient zero): kernels skip such neighbor entries.
  KOKKOS_INLINE_FUNCTION bool active() const {
    return XA != 0 || YA != 0 || YBi != 0 || YBj != 0 || YCii != 0 || YCij != 0;
  }

  /// The off-diagonal block R_ij alone (the sweeps' compact copy).
  KOKKOS_INLINE_FUNCTION PairCoupling coupling() const { return {d, XA, YA, YBi, YBj, YCij}; }
};

/// Coefficients of the pair (i, j) at gap h (sixPiEta = 6πη0). Zero beyond ξ_max.
/// squeezeLog = false drops X^A's log(1/ξ) term (LF_DEM keeps only the 1/ξ one;
/// docs/conventions.md).
KOKKOS_INLINE_FUNCTION PairResistance pairResistance(double ai, double aj, const Vec3& d, double h,
                                                     double sixPiEta, double xiMax, double delta,
                                                     bool squeezeLog = true) {
  PairResistance p;
  p.d = d;
  const double xi = 2 * h / (ai + aj);
  if (xi >= xiMax) return p;
  const double e = (xi > 0 ? xi : 0) + delta;  // in contact: the ξ = 0 value (the only dashpot)
  const double inv = 1 / e, lg = math::log(inv);
  const double lam = aj / ai, mal = ai / aj;
  using R = Resistance;
  const double A = sixPiEta * ai;                        // 6πη a_i
  const double Bi = (2.0 / 3) * sixPiEta * ai * ai;      // 4πη a_i²
  const double Bj = (2.0 / 3) * sixPiEta * aj * aj;      // 4πη a_j²
  const double C = (4.0 / 3) * sixPiEta * ai * ai * ai;  // 8πη a_i³
  const double xaLog = squeezeLog ? resistanceCoefficient(R::XA_log, lam) * lg : 0.0;
  p.XA = A * (resistanceCoefficient(R::XA_inv, lam) * inv + xaLog);
  p.YA = A * resistanceCoefficient(R::YA_log, lam) * lg;
  p.YBi = Bi * resistanceCoefficient(R::YB_log, lam) * lg;
  p.YBj = Bj * resistanceCoefficient(R::YB_log, mal) * lg;  // Y^B_22(λ) = −Y^B_11(1/λ), d → −d
  p.YCii = C * resistanceCoefficient(R::YC11_log, lam) * lg;
  p.YCij = C * resistanceCoefficient(R::YC12_log, lam) * lg;
  return p;
}

}  // namespace shearjam
