#pragma once
/// \file Preconditioner.hpp
/// The PCG preconditioner chosen at run time (solver.preconditioner), one interface:
/// update(op) → blocks that are not positive definite, apply(r, z) → z = M⁻¹ r.
#include "BlockJacobi.hpp"
#include "SolverTraits.hpp"
#include "SymmetricGaussSeidel.hpp"

namespace shearjam {

class Preconditioner {
 public:
  /// The default: what perf/ measured best on this backend (SolverTraits).
  explicit Preconditioner(PreconditionerKind kind = SolverTraits<ExecSpace>::preconditioner)
      : kind_(kind) {
    sgs_.incomplete = kind_ == PreconditionerKind::Dilu;
  }

  PreconditionerKind kind() const { return kind_; }
  /// Colors of the last multicolor update (0 for block Jacobi).
  int colors() const { return kind_ == PreconditionerKind::BlockJacobi ? 0 : sgs_.colors.count(); }
  /// DILU pivots of the last update that were not positive definite and fell back to D_i.
  int fallbacks() const { return kind_ == PreconditionerKind::Dilu ? sgs_.fallbacks : 0; }

  /// x: the positions (the multicolor sweeps order each color in space).
  int update(const ResistanceOperator& op, const Positions& x) {
    return kind_ == PreconditionerKind::BlockJacobi ? jacobi_.update(op) : sgs_.update(op, x);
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
  PreconditionerKind kind_;
  BlockJacobi jacobi_;
  SymmetricGaussSeidel sgs_;
};

}  // namespace shearjam
