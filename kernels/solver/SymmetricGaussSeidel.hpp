// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file SymmetricGaussSeidel.hpp
/// Symmetric block Gauss–Seidel preconditioner on the particles' 6×6 blocks,
///   M = (D̃ + L) D̃⁻¹ (D̃ + Lᵀ),  L = the blocks R_ij with j before i in the sweep order,
/// with D̃ either the diagonal blocks D (symmetric Gauss–Seidel) or the diagonal of the
/// zero-fill incomplete block factorization (DILU): D̃_i = D_i − Σ_{j∈L(i)} R_ij D̃_j⁻¹ R_ji.
/// M is SPD whenever every D̃_i is, so a D̃_i that is not falls back to D_i.
/// The order (SweepOrder.hpp) is a coloring on GPUs, and on host threads one domain per thread,
/// either pipelined (SweepPipeline.hpp) or an interior followed by the colored interface
/// (SolverTraits). The sweeps work on copies of r and z in that order, so a class writes
/// contiguous rows.
#include "core/CountsToOffsets.hpp"
#include "host/SweepPipeline.hpp"
#include "neighbors/SweepOrder.hpp"
#include "solver/BlockJacobi.hpp"
#include "solver/SolverTraits.hpp"

namespace shearjam {

struct SymmetricGaussSeidel {
  bool incomplete = true;  ///< DILU diagonal; false: the plain diagonal blocks
  ResistanceOperator op;   ///< the operator of the last update (Views: shallow)
  /// Colors, or this many domains (SolverTraits: the host's threads; 0 = colors).
  int domains = SolverTraits<ExecSpace>::sweepDomains();
  bool pipelined = false;  ///< domains without an interface, swept at once (host threads)
  SweepOrder order;
  View1<int> classStarts;    ///< order.start on the device
  SweepPipeline pipeline;    ///< the waits of a pipelined order
  NeighborList orderedList;  ///< the list the order belongs to (held, so it is never reused)
  int orderedLayout = -1;    ///< layout() when the order was built
  /// The neighbor list by position (row n = particle items(n); partner = the neighbor's
  /// position, entry = its index in the list): the sweeps then stream through memory.
  View1<int> rowStart, partner, entry;
  /// One side of every row's active pairs (PairResistance::active), compact in row order:
  /// row n's in [start(n), start(n + 1)), partner = the neighbor's position. A sweep then
  /// streams through its own side alone, with no test per entry.
  struct Side {
    View1<int> start, partner;
    View1<PairCoupling> pairs;
    bool descending = false;  ///< rows stored last first (the backward sweep's memory order)

    /// Row n's segment is [start(m), start(m + 1)).
    KOKKOS_INLINE_FUNCTION int slot(const int n) const {
      return descending ? static_cast<int>(start.extent(0)) - 2 - n : n;
    }
  };
  Side lower, upper;      ///< the partners before n (forward sweep), after n (backward); per update
  BlockMatrices inverse;  ///< D̃⁻¹ by position
  BlockMatrices diag;     ///< D by particle (work array of update)
  /// Also keep D̃ and D − 2D̃ by position, for the split (Eisenstat) PCG (EisenstatCg.hpp).
  bool split = false;
  BlockMatrices pivot, shift;
  View1<int> counts{"SGS::counts", 2};  ///< [0]: D_i not SPD, [1]: D̃_i replaced by D_i
  mutable View2<double> rc, zc;         ///< r and z by position
  int fallbacks = 0;                    ///< DILU pivots of the last update replaced by D_i
  /// A factorization to keep (D̃⁻¹, D̃ by position; a checkpoint's): the next update with
  /// refactor false keeps it if its order is built from `restoredList` (held: a rebuilt list
  /// never has its storage) with layout() `restoredLayout` and N rows.
  BlockMatrices restoredInverse, restoredPivot;
  NeighborList restoredList;
  int restoredLayout = -1;

  /// The order's kind in one number (checkpoints keep it with the factorization): 0 colors,
  /// D domains with a colored interface, −D pipelined domains (D ≥ 2: one domain is the same
  /// order either way).
  int layout() const { return domains > 1 && pipelined ? -domains : domains; }

  /// Factorizes; returns the number of diagonal blocks D_i that are not positive definite.
  /// With refactor false (and a factorization of this order to keep), L and D come from `a`
  /// but D̃ is kept from the last factorization: M stays SPD (D̃ is), the split identity
  /// holds (shift = D − 2D̃ anew), and the update has no sequential pass; D is not checked.
  int update(const ResistanceOperator& a, bool refactor = true) {
    op = a;
    const int N = static_cast<int>(a.radius.extent(0));
    bool keep = !refactor && static_cast<int>(inverse.extent(0)) == N &&
                split == (pivot.extent(0) > 0);  // pivots of this size and form to keep
    if (orderedList.neighbors.data() != a.list.neighbors.data() || orderedLayout != layout()) {
      keep = false;  // a new order: the pivots belong to the old one
      order = layout() < 0  ? pipelinedOrdering(a.list, N, domains)
              : domains > 0 ? domainOrdering(a.list, N, domains)
                            : greedyColoring(a.list, N);
      pipeline = order.pipelined ? SweepPipeline(order, a.list) : SweepPipeline();
      orderedList = a.list;
      orderedLayout = layout();
      classStarts = View1<int>("SGS::classStarts", order.start.extent(0));
      Kokkos::deep_copy(classStarts, order.start);
      listByPosition(N);
    }
    if (restoredInverse.extent(0) > 0) {  // once: kept only by the update that follows
      if (!refactor && restoredLayout == orderedLayout &&
          a.list.neighbors.data() == restoredList.neighbors.data() &&
          static_cast<int>(restoredInverse.extent(0)) == N &&
          split == (restoredPivot.extent(0) > 0)) {
        inverse = restoredInverse, pivot = restoredPivot, keep = true;
        if (static_cast<int>(diag.extent(0)) != N) diag = BlockMatrices("SGS::diagonal", N);
        if (split && static_cast<int>(shift.extent(0)) != N) shift = BlockMatrices("SGS::shift", N);
      }
      restoredInverse = restoredPivot = BlockMatrices(), restoredList = NeighborList();
    }
    gatherActivePairs(a.pairs, N);
    if (keep) {
      if (split) {  // shift = D − 2D̃ with the new D
        a.diagonalBlocks(diag);
        auto items = order.items;
        auto d = diag, p = pivot, sh = shift;
        Kokkos::parallel_for(
            "SGS::shift", RangePolicy(0, N), KOKKOS_LAMBDA(const int n) {
              for (int q = 0; q < 6; ++q)
                for (int u = 0; u < 6; ++u) sh(n, q, u) = d(items(n), q, u) - 2 * p(n, q, u);
            });
      }
      return 0;
    }
    if (static_cast<int>(inverse.extent(0)) != N)
      inverse = BlockMatrices("SGS::inverse", N), diag = BlockMatrices("SGS::diagonal", N);
    if (split && static_cast<int>(pivot.extent(0)) != N)
      pivot = BlockMatrices("SGS::pivot", N), shift = BlockMatrices("SGS::shift", N);
    if (!split) pivot = shift = BlockMatrices();
    a.diagonalBlocks(diag);
    Kokkos::deep_copy(counts, 0);
    const FactorRow row{order.items, lower, diag, inverse, counts, incomplete, pivot, shift};
    forEachClass(true, "SGS::factor", row);
    auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), counts);
    fallbacks = h(1);
    return h(0);
  }

  /// back(i, z, sums): particle i's rows of z from sweep order; adds r·r, r·z to the sums.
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

  /// Gathers r into sweep order and runs both sweeps; returns back(i, z, sums), which copies
  /// particle i's rows into z and adds r·r, r·z to sums[c], sums[ncol + c]. The sums run in
  /// particle order, the same whatever the sweep order.
  ScatterRows sweeps(const View2<double>& r) const {
    const int n = static_cast<int>(r.extent(0)), ncol = static_cast<int>(r.extent(1));
    if (static_cast<int>(rc.extent(0)) != n || static_cast<int>(rc.extent(1)) != ncol)
      rc = View2<double>("SGS::rc", n, ncol), zc = View2<double>("SGS::zc", n, ncol);
    auto items = order.items;
    const View2<double> rcv = rc;
    Kokkos::parallel_for(
        "SGS::gather", RangePolicy(0, n / 6), KOKKOS_LAMBDA(const int m) {
          for (int c = 0; c < ncol; ++c)
            for (int q = 0; q < 6; ++q) rcv(6 * m + q, c) = r(6 * items(m) + q, c);
        });
    forEachClass(true, "SGS::forward", sweepRow(rc, zc, true));  // zc = (D̃+L)⁻¹ rc
    SweepRow backward = sweepRow(View2<double>(), zc, false);
    backward.keep = true;  // zc ← zc − D̃⁻¹ Lᵀ zc, i.e. (D̃+Lᵀ)⁻¹ D̃ zc
    forEachClass(false, "SGS::backward", backward);
    return ScatterRows{order.position, rc, zc, ncol};
  }

  /// z = M⁻¹ r: forward sweep (z = (D̃+L)⁻¹ r), then backward (z ← z − D̃⁻¹ Lᵀ z).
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

  /// lower and upper from the operator's pairs (lower: smaller rank): count each row's sides,
  /// scan, fill (the starts' entry 0 stays 0 from their allocation).
  void gatherActivePairs(const PairResistances& all, int N) {
    auto start = rowStart, part = partner, from = entry, rank = order.rank;
    auto lowerStart = lower.start, upperStart = upper.start;
    Kokkos::parallel_for(
        "SGS::countPairs", RangePolicy(0, N), KOKKOS_LAMBDA(const int n) {
          int before = 0, after = 0;
          for (int e = start(n); e < start(n + 1); ++e)
            if (all(from(e)).active()) ++(rank(part(e)) < rank(n) ? before : after);
          lowerStart(n + 1) = before, upperStart(N - n) = after;  // upper: descending
        });
    reserve(lower, countsToOffsets(lowerStart, N));
    reserve(upper, countsToOffsets(upperStart, N));
    const Side lo = lower, up = upper;
    Kokkos::parallel_for(
        "SGS::gatherPairs", RangePolicy(0, N), KOKKOS_LAMBDA(const int n) {
          int kl = lo.start(n), ku = up.start(up.slot(n));
          for (int e = start(n); e < start(n + 1); ++e) {
            const PairResistance& pe = all(from(e));
            if (!pe.active()) continue;
            const bool lowerSide = rank(part(e)) < rank(n);
            const Side& s = lowerSide ? lo : up;
            int& k = lowerSide ? kl : ku;
            s.pairs(k) = pe.coupling(), s.partner(k++) = part(e);
          }
        });
  }

  /// Room for `entries` pairs on a side (a quarter more, so that the next updates fit).
  static void reserve(Side& side, int entries) {
    if (static_cast<int>(side.pairs.extent(0)) >= entries) return;
    const int room = entries + entries / 4 + 16;
    side.pairs = View1<PairCoupling>("SGS::sidePairs", room);
    side.partner = View1<int>("SGS::sidePartner", room);
  }

  /// rowStart, partner and entry from the list and the order (host; once per order).
  void listByPosition(int N) {
    const auto offsets = Kokkos::create_mirror_view_and_copy(HostSpace(), orderedList.offsets);
    const auto nbr = Kokkos::create_mirror_view_and_copy(HostSpace(), orderedList.neighbors);
    const auto items = Kokkos::create_mirror_view_and_copy(HostSpace(), order.items);
    const auto position = Kokkos::create_mirror_view_and_copy(HostSpace(), order.position);
    const int entries = orderedList.pairs;
    HostInts start("SGS::rowStart", N + 1), part("SGS::partner", entries),
        ent("SGS::entry", entries);
    for (int n = 0, e = 0; n < N; ++n) {
      const int i = items(n);
      for (int k = offsets(i); k < offsets(i + 1); ++k, ++e) part(e) = position(nbr(k)), ent(e) = k;
      start(n + 1) = start(n) + offsets(i + 1) - offsets(i);
    }
    rowStart = View1<int>("SGS::rowStart", N + 1);
    partner = View1<int>("SGS::partner", entries);
    entry = View1<int>("SGS::entry", entries);
    lower.start = View1<int>("SGS::lowerStart", N + 1);
    upper.start = View1<int>("SGS::upperStart", N + 1), upper.descending = true;
    Kokkos::deep_copy(rowStart, start);
    Kokkos::deep_copy(partner, part);
    Kokkos::deep_copy(entry, ent);
  }

  /// Runs f(n) for every position n in sweep order (descending: the reverse). The domain
  /// interiors: one launch, a domain per thread, sequential inside. Colors: one launch per
  /// color, parallel inside. Pipelined domains: one launch (SweepPipeline).
  template <class F>
  void forEachClass(bool ascending, const char* label, const F& f) const {
    if (order.pipelined) {
      if constexpr (Kokkos::SpaceAccessibility<HostSpace, MemSpace>::accessible)
        pipeline.sweep(ascending, label, f);
      else
        Kokkos::abort("SymmetricGaussSeidel: pipelined sweeps need host memory");
      return;
    }
    const int C = order.count(), D = order.domains;
    if (ascending) forEachInterior(true, label, f);
    for (int k = 0; k < C - D; ++k) {
      const int c = ascending ? D + k : C - 1 - k;
      Kokkos::parallel_for(label, RangePolicy(order.start(c), order.start(c + 1)), f);
    }
    if (!ascending) forEachInterior(false, label, f);
  }

  /// The domain interiors of forEachClass (a member: nvcc takes no device lambda in a lambda).
  template <class F>
  void forEachInterior(bool ascending, const char* label, const F& f) const {
    if (order.domains == 0) return;
    const View1<int> start = classStarts;
    Kokkos::parallel_for(
        label, RangePolicy(0, order.domains), KOKKOS_LAMBDA(const int d) {
          if (ascending)
            for (int n = start(d); n < start(d + 1); ++n) f(n);
          else
            for (int n = start(d + 1) - 1; n >= start(d); --n) f(n);
        });
  }

  /// D̃ at position n (particle i = items(n)): D_i − Σ_{j before i} R_ij D̃_j⁻¹ R_ijᵀ.
  struct FactorRow {
    View1<int> items;
    Side lower;  ///< the partners before each position
    BlockMatrices diag, inv;
    View1<int> counts;
    bool dilu;
    BlockMatrices pivot, shift;  ///< when allocated: D̃ and D − 2D̃ by position (Eisenstat)

    KOKKOS_INLINE_FUNCTION void operator()(const int n) const {
      const int i = items(n);
      double m[6][6];
      for (int q = 0; q < 6; ++q)
        for (int s = 0; s < 6; ++s) m[q][s] = diag(i, q, s);
      for (int e = lower.start(n); dilu && e < lower.start(n + 1); ++e) {
        const int nj = lower.partner(e);
        double b[6][6], bd[6][6];
        lower.pairs(e).crossBlock(b);  // R_ij; R_ji = R_ijᵀ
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
      double d[6][6];  // D̃ itself
      for (int q = 0; q < 6; ++q)
        for (int s = 0; s < 6; ++s) d[q][s] = m[q][s];
      if (!invertSpd6(m)) {
        for (int q = 0; q < 6; ++q)
          for (int s = 0; s < 6; ++s) m[q][s] = d[q][s] = diag(i, q, s);
        Kokkos::atomic_add(&counts(dilu ? 1 : 0), 1);
        if (dilu && !invertSpd6(m)) Kokkos::atomic_add(&counts(0), 1);
      }
      for (int q = 0; q < 6; ++q)
        for (int s = 0; s < 6; ++s) inv(n, q, s) = m[q][s];
      for (int q = 0; q < 6 && pivot.data(); ++q)
        for (int s = 0; s < 6; ++s)
          pivot(n, q, s) = d[q][s], shift(n, q, s) = diag(i, q, s) - 2 * d[q][s];
    }
  };

  /// One Gauss–Seidel row at position n (rows by position); every sweep is this kernel:
  ///   out_n = [keep] out_n + D̃⁻¹ (s_n − Σ_{j before n (lower) / after n} R_nj out_j),
  ///   s_n = src_n [+ shift_n t_n]  (no src: 0; no shift: no term).
  /// With z given, src_n ← γ z_n + β src_n first (the CG direction update, fused).
  struct SweepRow {
    Side side;  ///< the partners before n (forward sweep) or after n (backward)
    BlockMatrices inv;
    View2<double> src, out;
    int ncol = 0;
    bool keep = false;  ///< add to out_n instead of replacing it
    BlockMatrices shift;
    View2<double> t;
    View2<double> z;
    ColumnScalars gamma, beta;

    KOKKOS_INLINE_FUNCTION void operator()(const int n) const { withColumnCount(*this, ncol, n); }

    template <int NC>
    KOKKOS_INLINE_FUNCTION void row(const int n) const {
      double s[NC][6] = {};
      for (int col = 0; col < NC && src.data(); ++col)
        for (int q = 0; q < 6; ++q) {
          double v = src(6 * n + q, col);
          if (z.data())
            src(6 * n + q, col) = v = gamma.v[col] * z(6 * n + q, col) + beta.v[col] * v;
          s[col][q] = v;
        }
      for (int col = 0; col < NC && shift.data(); ++col)
        for (int q = 0; q < 6; ++q)
          for (int u = 0; u < 6; ++u) s[col][q] += shift(n, q, u) * t(6 * n + u, col);
      const int m = side.slot(n);  // each pair read once for all columns
      for (int e = side.start(m); e < side.start(m + 1); ++e) {
        const int nj = side.partner(e);
        const PairCoupling& pk = side.pairs(e);
        for (int col = 0; col < NC; ++col) {
          Vec3 fk, tk;  // R_nj out_j
          pk.applyPartner(load3(out, 6 * nj, col), load3(out, 6 * nj + 3, col), fk, tk);
          const double v[6] = {fk.x, fk.y, fk.z, tk.x, tk.y, tk.z};
          for (int q = 0; q < 6; ++q) s[col][q] -= v[q];
        }
      }
      for (int col = 0; col < NC; ++col) {
        double o[6];
        for (int q = 0; q < 6; ++q) {
          double v = keep ? out(6 * n + q, col) : 0.0;
          for (int u = 0; u < 6; ++u) v += inv(n, q, u) * s[col][u];
          o[q] = v;
        }
        for (int q = 0; q < 6; ++q) out(6 * n + q, col) = o[q];
      }
    }
  };

  /// out = D̃⁻¹ (src − Σ_{partners before (lower) / after} R out), vectors by position.
  SweepRow sweepRow(const View2<double>& src, const View2<double>& out, bool lowerSide) const {
    SweepRow row;
    row.side = lowerSide ? lower : upper, row.inv = inverse;
    row.src = src, row.out = out, row.ncol = static_cast<int>(out.extent(1));
    return row;
  }
};

}  // namespace shearjam
