// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Preconditioner.hpp
/// The PCG preconditioner chosen at run time (solver.preconditioner), one interface:
/// update(op) → blocks that are not positive definite, apply(r, z) → z = M⁻¹ r, and
/// solve(op, b, x, …): PCG with M, split by Eisenstat's trick where M is a Gauss–Seidel/DILU
/// one and split() is on (the default: SolverTraits).
#include "solver/BlockJacobi.hpp"
#include "solver/ConjugateGradient.hpp"
#include "solver/EisenstatCg.hpp"
#include "solver/SolverTraits.hpp"
#include "solver/SymmetricGaussSeidel.hpp"

namespace shearjam {

class Preconditioner {
 public:
  /// The default: what perf/ measured best on this backend (SolverTraits).
  explicit Preconditioner(PreconditionerKind kind = SolverTraits<ExecSpace>::preconditioner)
      : kind_(kind) {
    sgs_.incomplete = kind_ == PreconditionerKind::Dilu;
    sgs_.split = SolverTraits<ExecSpace>::split;
  }

  PreconditionerKind kind() const { return kind_; }
  /// Classes (colors or domains) of the sweep order of the last update (0: block Jacobi).
  int classes() const { return kind_ == PreconditionerKind::BlockJacobi ? 0 : sgs_.order.count(); }
  /// Domain interiors that lead the sweep order (0: colors only); see SweepOrder.hpp.
  int domains() const { return kind_ == PreconditionerKind::BlockJacobi ? 0 : sgs_.order.domains; }
  /// Sweeps by colors (0) or by this many domains; the default is SolverTraits'.
  void setDomains(int domains) { sgs_.domains = domains; }
  /// Domains pipelined (no colored interface; host memory only) or with a colored interface.
  void setPipelined(bool on) { sgs_.pipelined = on && kHostMemory; }
  bool pipelined() const {
    return kind_ != PreconditionerKind::BlockJacobi && sgs_.order.pipelined;
  }
  /// DILU pivots of the last update that were not positive definite and fell back to D_i.
  int fallbacks() const { return kind_ == PreconditionerKind::Dilu ? sgs_.fallbacks : 0; }

  /// Gauss–Seidel/DILU: PCG by Eisenstat's trick (true) or plainly (false); update() next.
  void setSplit(bool on) { sgs_.split = on; }
  bool split() const { return kind_ != PreconditionerKind::BlockJacobi && sgs_.split; }

  /// How split solves treat several right-hand sides (SolverTraits.hpp). Threads and Team
  /// need host memory (elsewhere they fall back to Sequential); Threads sweeps one domain, Team
  /// a pipelined domain per host thread; update() next.
  void setColumnSolve(ColumnSolve mode) {
    const bool hostOnly = mode == ColumnSolve::Threads || mode == ColumnSolve::Team;
    columns_ = hostOnly && !kHostMemory ? ColumnSolve::Sequential : mode;
    if (columns_ == ColumnSolve::Threads) sgs_.domains = 1, sgs_.pipelined = false;
    if (columns_ == ColumnSolve::Team)
      sgs_.domains = Kokkos::DefaultHostExecutionSpace().concurrency(), sgs_.pipelined = true;
  }
  ColumnSolve columnSolve() const { return columns_; }

  /// A x = b by PCG with this preconditioner, updated from A (x: the initial guess). Column c
  /// stops at |r_c| ≤ tolerance · scale.v[c], or · |b_c| where scale.v[c] is 0 (the default).
  CgResult solve(const ResistanceOperator& A, const View2<double>& b, const View2<double>& x,
                 double tolerance, int maxIterations, CgWorkspace& work,
                 const ColumnScalars& scale = {}) const {
    if (!split()) return conjugateGradient(A, *this, b, x, tolerance, maxIterations, work, scale);
    const int ncol = static_cast<int>(b.extent(1));
    if constexpr (kHostMemory) {  // also one column: its solve without launches
      if (columns_ == ColumnSolve::Threads)
        return eisenstatByColumns(A, sgs_, b, x, tolerance, maxIterations, work, scale);
      if (columns_ == ColumnSolve::Team)
        return eisenstatByTeam(A, sgs_, b, x, tolerance, maxIterations, work, scale);
    }
    if (ncol == 1 || columns_ == ColumnSolve::Fused)
      return eisenstatConjugateGradient(A, sgs_, b, x, tolerance, maxIterations, work, scale);
    CgResult out{0, 0, true};
    for (int c = 0; c < ncol; ++c)
      out = worstOf(out, eisenstatConjugateGradient(A, sgs_, columnOf(b, c), columnOf(x, c),
                                                    tolerance, maxIterations, work, scale.of(c)));
    return out;
  }

  /// Gauss–Seidel/DILU: the factorization update(op, false) would keep (D̃⁻¹ and, split, D̃,
  /// by sweep position; empty before the first update and for block Jacobi), and the layout
  /// of its order (SymmetricGaussSeidel::layout). For checkpoints: keepFactorization hands them,
  /// with the neighbor list their order was built from, to the next update, which keeps them
  /// only for that list (a step that rebuilds the list first refactors).
  const BlockMatrices& keptInverse() const { return sgs_.inverse; }
  const BlockMatrices& keptPivots() const { return sgs_.pivot; }
  int keptLayout() const { return sgs_.orderedLayout; }
  void keepFactorization(const BlockMatrices& inverse, const BlockMatrices& pivot, int layout,
                         const NeighborList& list) {
    sgs_.restoredInverse = inverse, sgs_.restoredPivot = pivot, sgs_.restoredLayout = layout;
    sgs_.restoredList = list;
  }

  /// refactor false: Gauss–Seidel/DILU keep the last factorization's pivots D̃ (see
  /// SymmetricGaussSeidel::update); block Jacobi always refactors.
  int update(const ResistanceOperator& op, bool refactor = true) {
    return kind_ == PreconditionerKind::BlockJacobi ? jacobi_.update(op)
                                                    : sgs_.update(op, refactor);
  }
  void apply(const View2<double>& r, const View2<double>& z) const {
    if (kind_ == PreconditionerKind::BlockJacobi)
      jacobi_.apply(r, z);
    else
      sgs_.apply(r, z);
  }
  /// z = M⁻¹ r and sums = (r·r per column, then r·z per column), fused.
  void applyDot(const View2<double>& r, const View2<double>& z, const HostSums& sums) const {
    if (kind_ == PreconditionerKind::BlockJacobi)
      jacobi_.applyDot(r, z, sums);
    else
      sgs_.applyDot(r, z, sums);
  }

  static const char* name(ColumnSolve c) {
    return c == ColumnSolve::Fused        ? "fused"
           : c == ColumnSolve::Sequential ? "sequential"
           : c == ColumnSolve::Threads    ? "threads"
                                          : "team";
  }
  static const char* name(PreconditionerKind k) {
    switch (k) {
      case PreconditionerKind::BlockJacobi:
        return "block_jacobi";
      case PreconditionerKind::SymmetricGaussSeidel:
        return "sgs";
      default:
        return "dilu";
    }
  }

 private:
  static constexpr bool kHostMemory =
      Kokkos::SpaceAccessibility<Kokkos::HostSpace, MemSpace>::accessible;
  PreconditionerKind kind_;
  ColumnSolve columns_ = ColumnSolve::Fused;
  BlockJacobi jacobi_;
  SymmetricGaussSeidel sgs_;
};

}  // namespace shearjam
