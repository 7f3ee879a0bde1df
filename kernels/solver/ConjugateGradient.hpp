// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ConjugateGradient.hpp
/// Preconditioned conjugate gradients on several right-hand sides at once (one operator pass
/// serves every column), one scalar pair (α, β) per column; a column stops updating once it
/// has converged. Each iteration is four launches and two host synchronizations: the operator
/// apply with pᵀAp, the x/r update, the preconditioner with rᵀr and rᵀz, the direction.
/// Operator and Preconditioner provide apply(x, y) and applyDot(x, y, sums) (ColumnSums.hpp).
#include "KokkosCompat.hpp"
#include "core/ColumnSums.hpp"
#include "core/Spaces.hpp"

namespace shearjam {

struct CgResult {
  int iterations = 0;
  double residual = 0;  ///< largest relative residual |r|/|b| (or |r|/scale) over the columns
  bool converged = false;
};

/// The result of two solves (of different columns) taken as one: the more iterations, the
/// larger residual, converged if both are. Start from CgResult{0, 0, true}.
inline CgResult worstOf(const CgResult& a, const CgResult& b) {
  return {a.iterations > b.iterations ? a.iterations : b.iterations,
          a.residual > b.residual ? a.residual : b.residual, a.converged && b.converged};
}

/// Column c of a multi-vector, as a one-column multi-vector (LayoutLeft: contiguous).
inline View2<double> columnOf(const View2<double>& a, int c) {
  return Kokkos::subview(a, Kokkos::ALL(), std::make_pair(c, c + 1));
}

/// The work vectors of one split (Eisenstat) solve: Views of a CgWorkspace, or of one of its
/// columns.
struct CgVectors {
  View2<double> r, z, p, Ap, t, v, rh;

  CgVectors column(int c) const {
    return {columnOf(r, c), columnOf(z, c), columnOf(p, c), columnOf(Ap, c),
            columnOf(t, c), columnOf(v, c), columnOf(rh, c)};
  }
};

/// Work vectors, kept between solves so a time step allocates nothing.
struct CgWorkspace {
  View2<double> r, z, p, Ap;
  View2<double> t, v, rh;  ///< the split (Eisenstat) PCG's further vectors (EisenstatCg.hpp)
  HostSums sums{"CG::sums", 2 * kMaxColumns};
  void resize(int n, int ncol, bool split = false) {
    const auto fits = [&](const View2<double>& a) {
      return static_cast<int>(a.extent(0)) == n && static_cast<int>(a.extent(1)) == ncol;
    };
    if (!fits(r)) {
      r = View2<double>("CG::r", n, ncol), z = View2<double>("CG::z", n, ncol);
      p = View2<double>("CG::p", n, ncol), Ap = View2<double>("CG::Ap", n, ncol);
    }
    if (split && !fits(t)) {
      t = View2<double>("CG::t", n, ncol), v = View2<double>("CG::v", n, ncol);
      rh = View2<double>("CG::rh", n, ncol);
    }
  }
  CgVectors vectors() const { return {r, z, p, Ap, t, v, rh}; }
};

/// The CG's element-wise loops over NC columns. NC is a compile-time count so that the loops
/// vectorize: over a runtime count they were 1.6–2.7× slower than KokkosBlas's on one column
/// (perf/NOTES.md, session 35).
template <int NC>
struct CgResidual {  // r = b − Ap
  View2<double> r, b, Ap;
  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    for (int c = 0; c < NC; ++c) r(i, c) = b(i, c) - Ap(i, c);
  }
};
template <int NC>
struct CgUpdate {  // x += αp, r −= αAp
  View2<double> x, r, p, Ap;
  ColumnScalars alpha;
  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    for (int c = 0; c < NC; ++c) {
      x(i, c) += alpha.v[c] * p(i, c);
      r(i, c) -= alpha.v[c] * Ap(i, c);
    }
  }
};
template <int NC>
struct CgDirection {  // p = z + βp
  View2<double> p, z;
  ColumnScalars beta;
  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    for (int c = 0; c < NC; ++c) p(i, c) = z(i, c) + beta.v[c] * p(i, c);
  }
};

/// parallel_for over n rows of Loop<ncol>{members...} (ncol ≤ kMaxColumns).
template <template <int> class Loop, class... Members>
void forColumns(const char* label, int n, int ncol, const Members&... members) {
  const RangePolicy rows(0, n);
  switch (ncol) {
    case 1:
      return Kokkos::parallel_for(label, rows, Loop<1>{members...});
    case 2:
      return Kokkos::parallel_for(label, rows, Loop<2>{members...});
    case 3:
      return Kokkos::parallel_for(label, rows, Loop<3>{members...});
    default:
      static_assert(kMaxColumns == 4, "a case per column count");
      return Kokkos::parallel_for(label, rows, Loop<kMaxColumns>{members...});
  }
}

/// Solves A x = b for every column of b; x holds the initial guess on entry (warm start).
/// Column c has converged when |r_c| ≤ tolerance · s_c, s_c = scale.v[c] where that is positive
/// and |b_c| otherwise (the relative residual).
template <class Operator, class Preconditioner>
CgResult conjugateGradient(const Operator& A, const Preconditioner& M, const View2<double>& b,
                           const View2<double>& x, double tolerance, int maxIterations,
                           CgWorkspace& work, const ColumnScalars& scale = {}) {
  const int n = static_cast<int>(b.extent(0)), ncol = static_cast<int>(b.extent(1));
  if (ncol > kMaxColumns) Kokkos::abort("conjugateGradient: more columns than kMaxColumns");
  work.resize(n, ncol);
  const View2<double> r = work.r, z = work.z, p = work.p, Ap = work.Ap;
  const auto columns = Kokkos::subview(work.sums, std::make_pair(0, ncol));
  const auto both = Kokkos::subview(work.sums, std::make_pair(0, 2 * ncol));
  const HostSums pAp(columns), rrz(both);  // rrz: r·r per column, then r·z per column

  // Hand-written: KokkosBlas::dot is 1.9-5x faster, but this is 0.2% of a solve (perf/NOTES.md).
  squaredNorms("CG::bnorm", b, pAp);
  double bnorm[kMaxColumns], unit[kMaxColumns], rz[kMaxColumns];
  bool active[kMaxColumns];
  for (int c = 0; c < ncol; ++c) {
    bnorm[c] = math::sqrt(pAp(c));
    unit[c] = scale.v[c] > 0 ? scale.v[c] : bnorm[c];
    if (bnorm[c] == 0) Kokkos::deep_copy(Kokkos::subview(x, Kokkos::ALL(), c), 0.0);  // x = 0
  }

  A.apply(x, Ap);
  // Hand-written: KokkosBlas::update is 1.8x slower on 2 columns (perf/NOTES.md, session 35).
  forColumns<CgResidual>("CG::residual", n, ncol, r, b, Ap);
  M.applyDot(r, z, rrz);
  Kokkos::deep_copy(p, z);
  for (int c = 0; c < ncol; ++c) rz[c] = rrz(ncol + c);

  CgResult result;
  for (int it = 0;; ++it) {
    result.residual = 0;
    bool any = false;
    for (int c = 0; c < ncol; ++c) {
      const double rel = bnorm[c] > 0 ? math::sqrt(rrz(c)) / unit[c] : 0;
      result.residual = math::max(result.residual, rel);
      active[c] = rel > tolerance;
      any = any || active[c];
    }
    result.iterations = it;
    if (!any) {
      result.converged = true;
      return result;
    }
    if (it >= maxIterations) return result;

    A.applyDot(p, Ap, pAp);
    ColumnScalars alpha, beta;
    for (int c = 0; c < ncol; ++c) alpha.v[c] = active[c] && pAp(c) > 0 ? rz[c] / pAp(c) : 0;
    // Hand-written: two KokkosBlas::axpby are 1.6-2x slower on 2 columns (perf/NOTES.md).
    forColumns<CgUpdate>("CG::update", n, ncol, x, r, p, Ap, alpha);
    M.applyDot(r, z, rrz);
    for (int c = 0; c < ncol; ++c) {
      beta.v[c] = rz[c] != 0 ? rrz(ncol + c) / rz[c] : 0;
      rz[c] = rrz(ncol + c);
    }
    // Hand-written: KokkosBlas::axpby is 1.3-1.45x slower on 2 columns (perf/NOTES.md).
    forColumns<CgDirection>("CG::direction", n, ncol, p, z, beta);
  }
}

/// One-off solve with its own work vectors.
template <class Operator, class Preconditioner>
CgResult conjugateGradient(const Operator& A, const Preconditioner& M, const View2<double>& b,
                           const View2<double>& x, double tolerance, int maxIterations) {
  CgWorkspace work;
  return conjugateGradient(A, M, b, x, tolerance, maxIterations, work);
}

}  // namespace shearjam
