// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ResistanceOperator.hpp
/// The 6N×6N resistance R_FU = Stokes drag (6πη a, 8πη a³ on the diagonal) + pair lubrication,
/// applied matrix-free from per-entry coefficients; each particle writes only its own rows.
/// Generalized vectors are 6N-long columns: (U_x, U_y, U_z, Ω_x, Ω_y, Ω_z) per particle.
#include "core/ColumnSums.hpp"
#include "core/GeneralizedVector.hpp"
#include "neighbors/PairGeometry.hpp"
#include "physics/Lubrication.hpp"

namespace shearjam {

using PairResistances = View1<PairResistance>;
using BlockMatrices = Kokkos::View<double* [6][6], MemSpace>;

struct ResistanceOperator {
  View1<double> radius;
  NeighborList list;
  PairResistances pairs;      ///< one per neighbor entry
  double sixPiEta = 1;        ///< 6πη0 in simulation units
  bool squeezeLog = true;     ///< X^A with its log(1/ξ) term (false: LF_DEM's 1/ξ alone)
  bool contactLever = false;  ///< E∞ forcing over the lever a_i + a_j (LF_DEM's R_FE) not |r_ij|

  int rows() const { return 6 * static_cast<int>(radius.extent(0)); }

  /// Fills the per-entry coefficients from the current geometry.
  void update(const PairGeometries& geom, double xiMax, double delta) {
    const int N = static_cast<int>(radius.extent(0));
    if (static_cast<int>(pairs.extent(0)) < list.pairs)
      pairs = PairResistances("ResistanceOperator::pairs", list.pairs);
    auto a = radius;
    auto offsets = list.offsets;
    auto nbr = list.neighbors;
    auto p = pairs;
    const double eta6 = sixPiEta;
    const bool log = squeezeLog;
    Kokkos::parallel_for(
        "ResistanceOperator::coefficients", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
          for (int k = offsets(i); k < offsets(i + 1); ++k)
            p(k) = pairResistance(a(i), a(nbr(k)), geom(k).d, geom(k).h, eta6, xiMax, delta, log);
        });
  }

  /// row(i, sums): particle i's rows of y = R x; adds x_i·y_i to sums[c] unless sums is null.
  /// (A named functor, not a returned lambda: nvcc forbids extended lambdas in functions
  /// with a deduced return type.)
  struct Rows {
    View1<double> a;
    View1<int> offsets, nbr;
    PairResistances p;
    View2<double> x, y;
    double eta6;
    int ncol;

    KOKKOS_INLINE_FUNCTION void operator()(const int i, double* sums) const {
      withColumnCount(*this, ncol, i, sums);
    }

    template <int NC>
    KOKKOS_INLINE_FUNCTION void row(const int i, double* sums) const {
      const double ai = a(i);
      Vec3 u[NC], w[NC], f[NC], t[NC];
      for (int c = 0; c < NC; ++c) {
        u[c] = load3(x, 6 * i, c), w[c] = load3(x, 6 * i + 3, c);
        f[c] = (eta6 * ai) * u[c];                        // 6πη a U
        t[c] = ((4.0 / 3) * eta6 * ai * ai * ai) * w[c];  // 8πη a³ Ω
      }
      for (int k = offsets(i); k < offsets(i + 1); ++k) {  // each pair read once for all columns
        const PairResistance& pk = p(k);
        if (!pk.active()) continue;
        const int j = nbr(k);
        for (int c = 0; c < NC; ++c) {
          Vec3 fk, tk;
          pk.apply(u[c] - load3(x, 6 * j, c), w[c], load3(x, 6 * j + 3, c), fk, tk);
          f[c] += fk;
          t[c] += tk;
        }
      }
      for (int c = 0; c < NC; ++c) {
        store3(y, 6 * i, c, f[c]);
        store3(y, 6 * i + 3, c, t[c]);
        if (sums) sums[c] += dot(u[c], f[c]) + dot(w[c], t[c]);
      }
    }
  };
  Rows rows(const View2<double>& x, const View2<double>& y) const {
    return {
        radius, list.offsets, list.neighbors, pairs, x, y, sixPiEta, static_cast<int>(x.extent(1))};
  }

  /// y = R x, column by column.
  void apply(const View2<double>& x, const View2<double>& y) const {
    const auto row = rows(x, y);
    Kokkos::parallel_for(
        "ResistanceOperator::apply", RangePolicy(0, static_cast<int>(radius.extent(0))),
        KOKKOS_LAMBDA(const int i) { row(i, nullptr); });
  }

  /// y = R x and, in the same pass, sums(c) = x(:,c)·y(:,c) (PCG's pᵀRp).
  void applyDot(const View2<double>& x, const View2<double>& y, const HostSums& sums) const {
    reduceColumns("ResistanceOperator::applyDot", static_cast<int>(radius.extent(0)), rows(x, y),
                  sums);
  }

  /// Column `col` of b = R_FE:E∞ = −R_lub·V∞ (the singular terms see only the relative motion
  /// of the surfaces, so the ambient shear enters through the affine pair velocities):
  /// ΔU∞ = γ̇ (r_ij)_y e_x (Lees–Edwards minimum image), Ω∞ = −(γ̇/2) e_z. With contactLever
  /// (LF_DEM's forms): a lubricating pair takes the affine motion at the lever (a_i + a_j) r̂_ij,
  /// which is Jeffrey's G:E∞ and H:E∞ (their singular terms are R_FU applied to E∞·(a_i + a_j) r̂;
  /// the rigid rotation then cancels exactly, as at contact); a touching pair is a dashpot driven
  /// by the centres' U∞, its torque the contact-point couple a_i n × F.
  void affineForcing(const PairGeometries& geom, double rate, const View2<double>& b,
                     int col) const {
    const int N = static_cast<int>(radius.extent(0));
    auto a = radius;
    auto offsets = list.offsets;
    auto nbr = list.neighbors;
    auto p = pairs;
    const bool contact = contactLever;
    Kokkos::parallel_for(
        "ResistanceOperator::affineForcing", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
          const Vec3 wInf{0, 0, -0.5 * rate};
          Vec3 f, t;
          for (int k = offsets(i); k < offsets(i + 1); ++k) {
            const PairGeometry& g = geom(k);
            const bool touching = g.h <= 0;
            const double lever = contact && !touching ? (a(i) + a(nbr(k))) / norm(g.rij) : 1.0;
            Vec3 fk, tk;
            p(k).apply(Vec3{rate * g.rij.y * lever, 0, 0}, wInf, wInf, fk, tk);
            f -= fk;
            t -= contact && touching ? a(i) * cross(g.d, fk) : tk;  // the couple of F = −fk
          }
          store3(b, 6 * i, col, f);
          store3(b, 6 * i + 3, col, t);
        });
  }

  /// Each particle's 6×6 diagonal block (drag + the self parts of its pairs).
  void diagonalBlocks(const BlockMatrices& blocks) const {
    const int N = static_cast<int>(radius.extent(0));
    auto a = radius;
    auto offsets = list.offsets;
    auto p = pairs;
    const double eta6 = sixPiEta;
    Kokkos::parallel_for(
        "ResistanceOperator::diagonalBlocks", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
          double m[6][6] = {};
          const double ai = a(i);
          for (int q = 0; q < 3; ++q)
            m[q][q] = eta6 * ai, m[q + 3][q + 3] = (4.0 / 3) * eta6 * ai * ai * ai;
          for (int k = offsets(i); k < offsets(i + 1); ++k) p(k).addSelfBlock(m);
          for (int q = 0; q < 6; ++q)
            for (int s = 0; s < 6; ++s) blocks(i, q, s) = m[q][s];
        });
  }
};

}  // namespace shearjam
