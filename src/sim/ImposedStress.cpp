// SPDX-License-Identifier: BSD-3-Clause
#include "sim/ImposedStress.hpp"

#include <cmath>

#include "sim/Units.hpp"
#include "solver/StressColumns.hpp"

namespace shearjam {

ImposedStress::ImposedStress(double target, double jamRate, int rows)
    : active_(true),
      target_(target),
      jamRate_(jamRate),
      columns_("ImposedStress::columns", rows, 2) {}

void ImposedStress::keepStart() {
  if (columnsAtStart_.extent(0) != columns_.extent(0))
    columnsAtStart_ =
        View2<double>("ImposedStress::columnsAtStart", columns_.extent(0), columns_.extent(1));
  Kokkos::deep_copy(columnsAtStart_, columns_);
}

void ImposedStress::restoreStart() {
  Kokkos::deep_copy(columns_, columnsAtStart_);
}

ImposedStress::Solved ImposedStress::solve(VelocitySolve& v, double& rate, double volume,
                                           double tolerance, const View2<double>& W) {
  // Column A: the unit rate's forcing; column B: the pair forces at rest.
  v.affineForcing(1.0, 0);
  const PairVirials pairs = v.pairForces(1, true);
  v.guess(columns_);
  const View2<double>& rhs = v.rhs();
  const ColumnGram g = columnGram(rhs, gramSums_);
  // The columns' tolerance shares need γ̇, which the solve yields. Column B is solved as W₀
  // around the last rate, whose change per evaluation is small (a few 10⁻⁴ of it), so column
  // A needs little accuracy: its residual counts with the change alone (columnUnits). The
  // expected change is kRateChangeMargin times the last one; the first evaluation (no last
  // change) splits (A, B) plainly. If the γ̇ found breaks the bound, the solve goes on from its
  // result around the γ̇ found (2–6% of the evaluations at N = 500–2000), until the bound holds.
  const double before = rate;
  double base = rateChange_ >= 0 ? rate : 0.0;
  double change = rateChange_ >= 0 ? kRateChangeMargin * rateChange_ : std::fabs(rate);
  Solved s;
  StressParts a, b;
  for (int pass = 1;; ++pass) {
    s.passes = pass;
    const ColumnScalars unit =
        columnUnits(g, rate, base, change, base != 0 ? kAroundRateShare : 0.5);
    double residual = 0;
    shiftColumn(rhs, base), shiftColumn(columns_, base);
    s.cgIterations += v.solve(columns_, unit, pass > 1, residual);
    shiftColumn(rhs, -base), shiftColumn(columns_, -base);
    a = v.stress(columns_, 0, 1.0, nullptr);
    b = v.stress(columns_, 1, 0.0, &pairs);
    const double sigmaA = a.part[kHydro].xy / volume + 1 / kSixPi;
    double sumB = 0;  // every part: the hydrodynamic one, then each pair term's
    for (const Sym3& part : b.part) sumB += part.xy;
    const double sigmaB = sumB / volume;
    rate = (target_ - sigmaB) / sigmaA;
    s.rateIndependentStress = sigmaB;
    // |r_c| ≤ residual · unit_c (the solve's units; its own |b_c| where unit is 0)
    const double unitA = unit.v[0] > 0 ? unit.v[0] : std::sqrt(g.aa);
    const double unitW = unit.v[1] > 0 ? unit.v[1] : g.combined(base);
    const double combined = g.combined(rate);
    s.cgResidual =
        combined > 0 ? residual * (std::fabs(rate - base) * unitA + unitW) / combined : 0;
    if (!(s.cgResidual > tolerance)) break;  // also NaN: the caller's finiteness check
    if (pass == kMaxSolvePasses) {
      s.converged = false;
      return s;
    }
    change = 2 * std::fabs(rate - base), base = rate;
  }
  rateChange_ = std::fabs(rate - before);
  combineColumns(columns_, rate, W);
  // The stress is linear in (W, γ̇) together, and its repulsive and contact parts do not
  // depend on W: the stress of γ̇ U_A + U_B is γ̇ σ_A + σ_B, with no pass of its own.
  s.stress = b;
  s.stress.part[kHydro] = a.part[kHydro] * rate;
  s.stress.part[kHydro] += b.part[kHydro];
  return s;
}

}  // namespace shearjam
