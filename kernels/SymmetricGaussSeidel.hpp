#pragma once
/// \file SymmetricGaussSeidel.hpp
/// Multicolor symmetric block Gauss–Seidel preconditioner on the particles' 6×6 blocks,
///   M = (D̃ + L) D̃⁻¹ (D̃ + Lᵀ),  L = the blocks R_ij with color(j) < color(i),
/// with D̃ either the diagonal blocks D (symmetric Gauss–Seidel) or the diagonal of the
/// zero-fill incomplete block factorization (DILU): D̃_i = D_i − Σ_{j∈L(i)} R_ij D̃_j⁻¹ R_ji.
/// M is SPD whenever every D̃_i is, so a D̃_i that is not falls back to D_i.
/// Each color is an independent set (Coloring.hpp), treated in parallel. The sweeps work on
/// copies of r and z in color order (position n of ColorClasses::items, x-sorted within a
/// color): a thread then writes contiguous rows and reads mostly rows it wrote itself. In
/// particle order, half the partner reads were cache lines last written by the other core,
/// which made 2 threads 2× slower than 1.
#include "BlockJacobi.hpp"
#include "Coloring.hpp"
#include "SolverTraits.hpp"

namespace shearjam {

struct SymmetricGaussSeidel {
  bool incomplete = true;  ///< DILU diagonal; false: the plain diagonal blocks
  ResistanceOperator op;   ///< the operator of the last update (Views: shallow)
  ColorClasses colors;
  View1<int> colorStarts;    ///< colors.start on the device
  NeighborList coloredList;  ///< the list the colors belong to (held, so it is never reused)
  BlockMatrices inverse;     ///< D̃⁻¹ by color-order position
  BlockMatrices diag;        ///< D by particle (work array of update)
  View1<int> counts{"SGS::counts", 2};  ///< [0]: D_i not SPD, [1]: D̃_i replaced by D_i
  mutable View2<double> rc, zc;         ///< r and z in color order
  int fallbacks = 0;                    ///< DILU pivots of the last update replaced by D_i

  /// Factorizes; returns the number of diagonal blocks D_i that are not positive definite.
  /// x: the positions (they order each color in space).
  int update(const ResistanceOperator& a, const Positions& x) {
    op = a;
    const int N = static_cast<int>(a.radius.extent(0));
    if (coloredList.neighbors.data() != a.list.neighbors.data() || colors.count() < 1) {
      colors = greedyColoring(a.list, x);
      coloredList = a.list;
      colorStarts = View1<int>("SGS::colorStarts", colors.start.extent(0));
      Kokkos::deep_copy(colorStarts, colors.start);
    }
    if (static_cast<int>(inverse.extent(0)) != N)
      inverse = BlockMatrices("SGS::inverse", N), diag = BlockMatrices("SGS::diagonal", N);
    a.diagonalBlocks(diag);
    Kokkos::deep_copy(counts, 0);
    const FactorRow row{
        colors.items, colors.color, colors.position, op.list.offsets, op.list.neighbors,
        op.pairs,     diag,         inverse,         counts,          incomplete};
    forEachColor(true, "SGS::factor", row);
    auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), counts);
    fallbacks = h(1);
    return h(0);
  }

  /// back(i, z, sums): particle i's rows of z from color order; adds r·r, r·z to the sums.
  struct ScatterRows {
    View1<int> position;
    View2<double> rc, zc;
    int ncol;

    KOKKOS_INLINE_FUNCTION void operator()(const int i, const View2<double>& z,
                                           double* sums) const {
      const int m = position(i);
      for (int c = 0; c < ncol; ++c) {
        double rr = 0, rz = 0;
        for (int q = 0; q < 6; ++q) {
          const double zq = zc(6 * m + q, c), rq = rc(6 * m + q, c);
          z(6 * i + q, c) = zq;
          rr += rq * rq, rz += rq * zq;
        }
        if (sums) sums[c] += rr, sums[ncol + c] += rz;
      }
    }
  };

  /// Gathers r into color order and runs both sweeps; returns back(i, z, sums), which copies
  /// particle i's rows into z and adds r·r, r·z to sums[c], sums[ncol + c]. The sums run in
  /// particle order: the color order depends on the positions at the last coloring, and a
  /// restarted run must add in the same order to stay bit-identical.
  ScatterRows sweeps(const View2<double>& r) const {
    const int n = static_cast<int>(r.extent(0)), ncol = static_cast<int>(r.extent(1));
    if (static_cast<int>(rc.extent(0)) != n || static_cast<int>(rc.extent(1)) != ncol)
      rc = View2<double>("SGS::rc", n, ncol), zc = View2<double>("SGS::zc", n, ncol);
    auto items = colors.items;
    const View2<double> rcv = rc;
    Kokkos::parallel_for(
        "SGS::gather", RangePolicy(0, n / 6), KOKKOS_LAMBDA(const int m) {
          for (int c = 0; c < ncol; ++c)
            for (int q = 0; q < 6; ++q) rcv(6 * m + q, c) = r(6 * items(m) + q, c);
        });
    for (int pass = 0; pass < 2; ++pass) {
      const bool forward = pass == 0;
      const SweepRow row{colors.color,
                         colors.position,
                         op.list.offsets,
                         op.list.neighbors,
                         op.pairs,
                         inverse,
                         colors.items,
                         rc,
                         zc,
                         ncol,
                         forward};
      forEachColor(forward, forward ? "SGS::forward" : "SGS::backward", row);
    }
    return ScatterRows{colors.position, rc, zc, ncol};
  }

  /// z = M⁻¹ r: forward sweep over the colors (z = (D̃+L)⁻¹ r), then backward
  /// (z ← z − D̃⁻¹ Lᵀ z, highest color first).
  void apply(const View2<double>& r, const View2<double>& z) const {
    const auto back = sweeps(r);
    Kokkos::parallel_for(
        "SGS::scatter", RangePolicy(0, static_cast<int>(r.extent(0)) / 6),
        KOKKOS_LAMBDA(const int i) { back(i, z, nullptr); });
  }

  /// z = M⁻¹ r and sums = (r·r, r·z) per column (2 ncol values), the sums in the last pass.
  void applyDot(const View2<double>& r, const View2<double>& z, const HostSums& sums) const {
    const auto back = sweeps(r);
    reduceColumns(
        "SGS::scatterDot", static_cast<int>(r.extent(0)) / 6,
        KOKKOS_LAMBDA(const int i, double* s) { back(i, z, s); }, sums);
  }

  /// Runs f(n) for every color-order position n, one color after the other (ascending or
  /// descending), in parallel within a color.
  template <class F>
  void forEachColor(bool ascending, const char* label, const F& f) const {
    const int C = colors.count();
    if (SolverTraits<ExecSpace>::sweepInOneRegion) {
      // One parallel region, a team barrier between colors (host threads: a launch costs
      // about as much as a color's work at N ~ 10³).
      using Team = Kokkos::TeamPolicy<ExecSpace>;
      const View1<int> start = colorStarts;
      Kokkos::parallel_for(
          label, Team(1, ExecSpace().concurrency()), KOKKOS_LAMBDA(const Team::member_type& team) {
            for (int k = 0; k < C; ++k) {
              const int c = ascending ? k : C - 1 - k;
              Kokkos::parallel_for(Kokkos::TeamThreadRange(team, start(c), start(c + 1)), f);
              team.team_barrier();
            }
          });
    } else {
      for (int k = 0; k < C; ++k) {
        const int c = ascending ? k : C - 1 - k;
        Kokkos::parallel_for(label, RangePolicy(colors.start(c), colors.start(c + 1)), f);
      }
    }
  }

  /// D̃ at position n (particle i = items(n)): D_i − Σ_{color(j) < color(i)} R_ij D̃_j⁻¹ R_ijᵀ.
  struct FactorRow {
    View1<int> items, color, position, offsets, nbr;
    PairResistances p;
    BlockMatrices diag, inv;
    View1<int> counts;
    bool dilu;

    KOKKOS_INLINE_FUNCTION void operator()(const int n) const {
      const int i = items(n);
      double m[6][6];
      for (int q = 0; q < 6; ++q)
        for (int s = 0; s < 6; ++s) m[q][s] = diag(i, q, s);
      for (int k = offsets(i); dilu && k < offsets(i + 1); ++k) {
        const int j = nbr(k);
        if (color(j) >= color(i) || !p(k).active()) continue;
        const int nj = position(j);
        double b[6][6], bd[6][6];
        p(k).crossBlock(b);  // R_ij; R_ji = R_ijᵀ
        for (int q = 0; q < 6; ++q)
          for (int s = 0; s < 6; ++s) {
            double t = 0;
            for (int u = 0; u < 6; ++u) t += b[q][u] * inv(nj, u, s);
            bd[q][s] = t;
          }
        for (int q = 0; q < 6; ++q)
          for (int s = 0; s < 6; ++s) {
            double t = 0;
            for (int u = 0; u < 6; ++u) t += bd[q][u] * b[s][u];
            m[q][s] -= t;
          }
      }
      if (!invertSpd6(m)) {
        for (int q = 0; q < 6; ++q)
          for (int s = 0; s < 6; ++s) m[q][s] = diag(i, q, s);
        Kokkos::atomic_increment(&counts(dilu ? 1 : 0));
        if (dilu && !invertSpd6(m)) Kokkos::atomic_increment(&counts(0));
      }
      for (int q = 0; q < 6; ++q)
        for (int s = 0; s < 6; ++s) inv(n, q, s) = m[q][s];
    }
  };

  /// Forward (colors ascending): z_n = D̃⁻¹ (r_n − Σ_{color(j) < c} R_ij z_j).
  /// Backward (descending): z_n ← z_n − D̃⁻¹ Σ_{color(j) > c} R_ij z_j. Rows by position.
  struct SweepRow {
    View1<int> color, position, offsets, nbr;
    PairResistances p;
    BlockMatrices inv;
    View1<int> items;
    View2<double> r, z;
    int ncol;
    bool forward;

    KOKKOS_INLINE_FUNCTION void operator()(const int n) const {
      switch (ncol) {  // a compile-time column count keeps the accumulators in registers
        case 1:
          return row<1>(n);
        case 2:
          return row<2>(n);
        case 3:
          return row<3>(n);
        default:
          return row<kMaxColumns>(n);
      }
    }

    template <int NC>
    KOKKOS_INLINE_FUNCTION void row(const int n) const {
      const int i = items(n), ci = color(i);
      Vec3 f[NC], t[NC];
      for (int col = 0; col < NC; ++col)
        if (forward) f[col] = load3(r, 6 * n, col), t[col] = load3(r, 6 * n + 3, col);
      for (int k = offsets(i); k < offsets(i + 1); ++k) {  // each pair read once for all columns
        const int j = nbr(k), cj = color(j);
        if (forward ? cj >= ci : cj <= ci) continue;
        const PairResistance& pk = p(k);
        if (!pk.active()) continue;
        const int nj = position(j);
        for (int col = 0; col < NC; ++col) {
          Vec3 fk, tk;
          pk.apply(-load3(z, 6 * nj, col), Vec3{}, load3(z, 6 * nj + 3, col), fk, tk);
          f[col] -= fk;
          t[col] -= tk;
        }
      }
      for (int col = 0; col < NC; ++col) {
        const double s[6] = {f[col].x, f[col].y, f[col].z, t[col].x, t[col].y, t[col].z};
        double out[6];
        for (int q = 0; q < 6; ++q) {
          double v = forward ? 0.0 : z(6 * n + q, col);
          for (int u = 0; u < 6; ++u) v += inv(n, q, u) * s[u];
          out[q] = v;
        }
        for (int q = 0; q < 6; ++q) z(6 * n + q, col) = out[q];
      }
    }
  };
};

}  // namespace shearjam
