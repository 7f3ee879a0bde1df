// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file EisenstatCg.hpp
/// PCG with the Gauss–Seidel/DILU preconditioner M = (D̃+L) D̃⁻¹ (D̃+Lᵀ) by Eisenstat's trick
/// (S. C. Eisenstat, SIAM J. Sci. Stat. Comput. 2, 1 (1981)): CG on the split system
///   Â ŷ = X b,  Â = X A Xᵀ,  X = (D̃+L)⁻¹,  preconditioned by z = D̃ r̂,
/// has the iterates of PCG with M (x = Xᵀ ŷ), and its operator needs no pass of A: since
///   A = (D̃+L) + (D̃+Lᵀ) + (D − 2D̃),   Â p = t + X (p + (D − 2D̃) t),   t = Xᵀ p,
/// an iteration is one backward and one forward sweep. x is updated by α t (= Xᵀ α p).
/// The recurrence yields r̂ = X r, not r: the loop runs until |r|/|b|, estimated from
/// r̂ᵀD̃r̂ = rᵀM⁻¹r scaled by the ratio |r|/(rᵀM⁻¹r)^½ at the last true residual, meets the
/// tolerance; then one apply of A gives the true residual, and the loop goes on if it misses.
/// Every vector but b is kept in sweep order; the sums run in that order, which comes from
/// the neighbor list alone (a restart reproduces it).
/// The iterations are written once (eisenstatIterations) over a loop executor
/// (solver/EisenstatLoops.hpp): launched
/// kernels over every column at once; on host threads, one right-hand side per thread swept in
/// the calling thread (eisenstatByColumns: no barrier inside a solve); or every thread on each
/// right-hand side in turn, in one launch, over a pipelined order (eisenstatByTeam: two
/// barriers per iteration).
#include "solver/ConjugateGradient.hpp"
#include "solver/EisenstatLoops.hpp"
#include "solver/SymmetricGaussSeidel.hpp"

namespace shearjam {

namespace detail {

/// row(n, sums), n a position: out_n = b_i − (A x)_i, i = items(n); adds |out_n|² per column.
struct ResidualByPosition {
  View1<int> items;
  View2<double> b, Ax, out;
  int ncol;

  KOKKOS_INLINE_FUNCTION void operator()(const int n, double* sums) const {
    const int i = items(n);
    for (int c = 0; c < ncol; ++c)
      for (int q = 0; q < 6; ++q) {
        const double v = b(6 * i + q, c) - Ax(6 * i + q, c);
        out(6 * n + q, c) = v;
        sums[c] += v * v;
      }
  }
};

/// Rows of particle items(n) to position n (gather) or back (scatter), every column.
struct PermuteRows {
  View1<int> items;
  View2<double> byParticle, byPosition;
  bool gather;
  int ncol;

  KOKKOS_INLINE_FUNCTION void operator()(const int n) const {
    const int i = items(n);
    for (int c = 0; c < ncol; ++c)
      for (int q = 0; q < 6; ++q) {
        if (gather)
          byPosition(6 * n + q, c) = byParticle(6 * i + q, c);
        else
          byParticle(6 * i + q, c) = byPosition(6 * n + q, c);
      }
  }
};

/// row(n, sums): with step, x_n += α t_n and r̂_n −= α (t_n + v_n) (v_n + t_n = (Â p)_n);
/// then z_n = D̃_n r̂_n, and r̂_n·z_n is added per column.
struct StepRows {
  BlockMatrices pivot;
  View2<double> x, t, v, rh, z;  ///< all by position
  ColumnScalars alpha;
  bool step;
  int ncol;

  KOKKOS_INLINE_FUNCTION void operator()(const int n, double* sums) const {
    withColumnCount(*this, ncol, n, sums);
  }

  template <int NC>
  KOKKOS_INLINE_FUNCTION void row(const int n, double* sums) const {
    for (int c = 0; c < NC; ++c) {
      double r[6];
      for (int q = 0; q < 6; ++q) {
        r[q] = rh(6 * n + q, c);
        if (step) {
          const double tq = t(6 * n + q, c);
          x(6 * n + q, c) += alpha.v[c] * tq;
          rh(6 * n + q, c) = r[q] = r[q] - alpha.v[c] * (tq + v(6 * n + q, c));
        }
      }
      double rz = 0;
      for (int q = 0; q < 6; ++q) {
        double s = 0;
        for (int u = 0; u < 6; ++u) s += pivot(n, q, u) * r[u];
        z(6 * n + q, c) = s;
        rz += r[q] * s;
      }
      sums[c] += rz;
    }
  }
};

/// row(n, sums): adds p_n·(t_n + v_n) = p_n·(Â p)_n per column.
struct CurvatureRows {
  View2<double> p, t, v;
  int ncol;

  KOKKOS_INLINE_FUNCTION void operator()(const int n, double* sums) const {
    for (int c = 0; c < ncol; ++c)
      for (int q = 0; q < 6; ++q) sums[c] += p(6 * n + q, c) * (t(6 * n + q, c) + v(6 * n + q, c));
  }
};

/// out_n = from_n for every row (a copy), or 0 with no `from`.
struct CopyRows {
  View2<double> from, out;
  int ncol;

  KOKKOS_INLINE_FUNCTION void operator()(const int k) const {
    for (int c = 0; c < ncol; ++c) out(k, c) = from.data() ? from(k, c) : 0.0;
  }
};

/// row(i, nullptr): the rows of a functor that can also add sums, without them.
template <class Row>
struct WithoutSums {
  Row row;
  KOKKOS_INLINE_FUNCTION void operator()(const int i) const { row(i, nullptr); }
};

/// The iterations of eisenstatConjugateGradient (see there) over the loops of `loops`.
template <class Loops>
CgResult eisenstatIterations(const Loops& loops, const ResistanceOperator& A,
                             const SymmetricGaussSeidel& S, const View2<double>& b,
                             const View2<double>& x, double tolerance, int maxIterations,
                             const CgVectors& work, const ColumnScalars& scale) {
  const int n = static_cast<int>(b.extent(0)), ncol = static_cast<int>(b.extent(1)), N = n / 6;
  const auto items = S.order.items;
  double sums[kMaxColumns];
  double bnorm[kMaxColumns], unit[kMaxColumns], rnorm[kMaxColumns], rz[kMaxColumns];
  double ratio[kMaxColumns];  // |r|/(rᵀM⁻¹r)^½ at the last true residual
  // Hand-written: runs in InlineLoops/TeamLoops too, in one thread or team: no KokkosBlas there.
  loops.sum("Eisenstat::bnorm", n, SquaredNorms{b, ncol}, sums, ncol);
  bool zero = false;
  for (int c = 0; c < ncol; ++c) {
    bnorm[c] = math::sqrt(sums[c]), zero = zero || bnorm[c] == 0;
    unit[c] = scale.v[c] > 0 ? scale.v[c] : bnorm[c];  // |r_c| is measured in units of this
  }
  if (zero) {  // x = 0 in the columns with b = 0
    for (int c = 0; c < ncol; ++c)
      if (bnorm[c] == 0)
        loops.forEach("Eisenstat::zero", n, CopyRows{View2<double>(), columnOf(x, c), 1});
  }
  // x by position (work.r) during the iterations: the updates then stream through memory.
  const auto permute = [&](bool gather) {
    loops.forEach("Eisenstat::permute", N, PermuteRows{items, x, work.r, gather, ncol});
  };
  const auto trueResidual = [&](bool scatter) {  // work.v = b − A x by position; rnorm
    if (scatter) permute(false);                 // x from its iterate in work.r
    loops.forEach("ResistanceOperator::apply", N,
                  WithoutSums<ResistanceOperator::Rows>{A.rows(x, work.Ap)});
    loops.sum("Eisenstat::residual", N, ResidualByPosition{items, b, work.Ap, work.v, ncol}, sums,
              ncol);
    for (int c = 0; c < ncol; ++c) rnorm[c] = math::sqrt(sums[c]);
  };
  // The iteration's kernels, built once: host threads that copy Views in every iteration
  // contend for their shared reference counts.
  StepRows step{S.pivot, work.r, work.t, work.v, work.rh, work.z, ColumnScalars{}, false, ncol};
  SymmetricGaussSeidel::SweepRow back = S.sweepRow(work.p, work.t, false);  // t = (D̃+Lᵀ)⁻¹ p
  back.z = work.z;
  SymmetricGaussSeidel::SweepRow forward =
      S.sweepRow(work.p, work.v, true);  // v = (D̃+L)⁻¹ (p + (D − 2D̃) t)
  forward.shift = S.shift, forward.t = work.t;
  const CurvatureRows curvature{work.p, work.t, work.v, ncol};

  trueResidual(false);
  permute(true);
  loops.sweep(S, true, "Eisenstat::setup", S.sweepRow(work.v, work.rh, true));  // r̂ = X r
  loops.sum("Eisenstat::step", N, step, sums, ncol);
  for (int c = 0; c < ncol; ++c)
    rz[c] = sums[c], ratio[c] = rz[c] > 0 ? rnorm[c] / math::sqrt(rz[c]) : 0;
  loops.forEach("Eisenstat::direction", n, CopyRows{work.z, work.p, ncol});
  ColumnScalars gamma, beta;  // p ← γ z + β p, fused into the backward sweep
  for (int c = 0; c < ncol; ++c) beta.v[c] = 1;

  CgResult result;
  bool exact = true;  // rnorm is the true residual of the current x
  bool active[kMaxColumns];
  const auto estimate = [&]() {  // the largest |r|/|b| estimate; marks the unconverged columns
    bool any = false;
    result.residual = 0;
    for (int c = 0; c < ncol; ++c) {
      const double rel =
          bnorm[c] > 0 ? (exact ? rnorm[c] : ratio[c] * math::sqrt(rz[c])) / unit[c] : 0;
      result.residual = math::max(result.residual, rel);
      active[c] = rel > tolerance;
      any = any || active[c];
    }
    return any;
  };
  for (int it = 0;; ++it) {
    bool any = estimate();
    if (!any && !exact) {  // the estimate has converged: check the true residual
      trueResidual(true);
      exact = true;
      for (int c = 0; c < ncol; ++c) ratio[c] = rz[c] > 0 ? rnorm[c] / math::sqrt(rz[c]) : 0;
      any = estimate();
    }
    result.iterations = it;
    if (!any) {
      result.converged = true;
      return result;
    }
    if (it >= maxIterations) {
      permute(false);
      return result;
    }

    back.gamma = gamma, back.beta = beta;
    loops.sweep(S, false, "Eisenstat::backward", back);
    loops.sweep(S, true, "Eisenstat::forward", forward);
    loops.sum("Eisenstat::curvature", N, curvature, sums, ncol);
    ColumnScalars& alpha = step.alpha;
    for (int c = 0; c < ncol; ++c) alpha.v[c] = active[c] && sums[c] > 0 ? rz[c] / sums[c] : 0;
    step.step = true;
    loops.sum("Eisenstat::step", N, step, sums, ncol);
    for (int c = 0; c < ncol; ++c) {
      const bool moved = alpha.v[c] != 0;  // a column that did not step keeps its direction
      gamma.v[c] = moved ? 1 : 0;
      beta.v[c] = moved ? sums[c] / rz[c] : 1;
      if (moved) rz[c] = sums[c];
    }
    exact = false;
  }
}

inline void checkSplitSolve(const SymmetricGaussSeidel& S, int ncol) {
  if (ncol > kMaxColumns)
    Kokkos::abort("eisenstatConjugateGradient: more columns than kMaxColumns");
  if (!S.split) Kokkos::abort("eisenstatConjugateGradient: the preconditioner was not split");
}

}  // namespace detail

/// Solves A x = b for every column (x: the initial guess on entry) with M from S, which must
/// have been updated from A with S.split set. Same contract as conjugateGradient (scale
/// included); `residual` is the true |b − A x|/|b| (or /scale) at the end.
inline CgResult eisenstatConjugateGradient(const ResistanceOperator& A,
                                           const SymmetricGaussSeidel& S, const View2<double>& b,
                                           const View2<double>& x, double tolerance,
                                           int maxIterations, CgWorkspace& work,
                                           const ColumnScalars& scale = {}) {
  const int ncol = static_cast<int>(b.extent(1));
  detail::checkSplitSolve(S, ncol);
  work.resize(static_cast<int>(b.extent(0)), ncol, true);
  return detail::eisenstatIterations(detail::LaunchedLoops{work.sums}, A, S, b, x, tolerance,
                                     maxIterations, work.vectors(), scale);
}

/// The same solve with each column on its own host thread, swept sequentially in that thread
/// (no barrier inside a solve; S's order is best one domain). Host memory spaces only.
/// Iterations and residual are the largest over the columns; converged if every one is.
inline CgResult eisenstatByColumns(const ResistanceOperator& A, const SymmetricGaussSeidel& S,
                                   const View2<double>& b, const View2<double>& x, double tolerance,
                                   int maxIterations, CgWorkspace& work,
                                   const ColumnScalars& scale = {}) {
  const int ncol = static_cast<int>(b.extent(1));
  detail::checkSplitSolve(S, ncol);
  work.resize(static_cast<int>(b.extent(0)), ncol, true);
  const CgVectors all = work.vectors();
  if (ncol == 1)  // in this thread
    return detail::eisenstatIterations(detail::InlineLoops{}, A, S, b, x, tolerance, maxIterations,
                                       all, scale);
  CgVectors vectors[kMaxColumns];
  View2<double> bc[kMaxColumns], xc[kMaxColumns];
  for (int c = 0; c < ncol; ++c)
    vectors[c] = all.column(c), bc[c] = columnOf(b, c), xc[c] = columnOf(x, c);
  CgResult results[kMaxColumns];
  using Host = Kokkos::DefaultHostExecutionSpace;
  Kokkos::parallel_for("Eisenstat::columns",
                       Kokkos::RangePolicy<Host>(0, ncol, Kokkos::ChunkSize(1)), [&](const int c) {
                         results[c] = detail::eisenstatIterations(
                             detail::InlineLoops{}, A, S, bc[c], xc[c], tolerance, maxIterations,
                             vectors[c], scale.of(c));
                       });
  CgResult out{0, 0, true};
  for (int c = 0; c < ncol; ++c) out = worstOf(out, results[c]);
  return out;
}

/// The same solve by every host thread at once, one per domain of S's pipelined order
/// (SweepPipeline.hpp), on each column in turn, all in one launch: the iterations of the
/// sequential sweep in rank order. Host memory spaces only; without a team to run (one domain,
/// or more domains than threads) the columns are solved in turn in the calling thread.
/// Iterations and residual are the largest over the columns; converged if every one is.
inline CgResult eisenstatByTeam(const ResistanceOperator& A, const SymmetricGaussSeidel& S,
                                const View2<double>& b, const View2<double>& x, double tolerance,
                                int maxIterations, CgWorkspace& work,
                                const ColumnScalars& scale = {}) {
  const int ncol = static_cast<int>(b.extent(1)), N = static_cast<int>(b.extent(0)) / 6;
  detail::checkSplitSolve(S, ncol);
  work.resize(static_cast<int>(b.extent(0)), ncol, true);
  const CgVectors all = work.vectors();
  CgResult results[kMaxColumns];
  const auto solveColumns = [&](const auto& loops, bool keep) {  // keep: this thread's results
    for (int c = 0; c < ncol; ++c) {
      const CgResult r =
          detail::eisenstatIterations(loops, A, S, columnOf(b, c), columnOf(x, c), tolerance,
                                      maxIterations, all.column(c), scale.of(c));
      if (keep) results[c] = r;
    }
  };
  if (!S.order.pipelined || !S.pipeline.concurrent()) {
    solveColumns(detail::InlineLoops{}, true);
  } else {
    const int T = S.pipeline.domains();
    const HostSums partials("Eisenstat::partials", 2 * T * kMaxColumns);
    Kokkos::parallel_for(
        "Eisenstat::team", SweepPipeline::HostTeam(1, T), [&](const SweepPipeline::Member& m) {
          S.pipeline.reset(m.team_rank());
          m.team_barrier();
          solveColumns(detail::TeamLoops{m, S.pipeline, N, partials.data()}, m.team_rank() == 0);
        });
  }
  CgResult out{0, 0, true};
  for (int c = 0; c < ncol; ++c) out = worstOf(out, results[c]);
  return out;
}

}  // namespace shearjam
