// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file VelocitySolve.hpp
/// What a shear control (ImposedRate, ImposedStress) needs of the engine in one velocity
/// evaluation, for the state and time being evaluated: the right-hand side's parts, the PCG
/// solve and the stress of a solution. Simulation implements it; the controls say how the parts
/// combine into the velocities and the rate.
#include "core/ColumnSums.hpp"
#include "observables/Stress.hpp"

namespace shearjam {

class VelocitySolve {
 public:
  virtual ~VelocitySolve() = default;
  /// The right-hand side the solves read (6N rows, a column per solve).
  virtual const View2<double>& rhs() const = 0;
  /// rhs(:, column) = R_FE:E∞ at `rate` (the affine flow's forcing).
  virtual void affineForcing(double rate, int column) = 0;
  /// The pair forces added into rhs(:, column), or written there when `set`; their virials.
  virtual PairVirials pairForces(int column, bool set) = 0;
  /// The initial guess of x (the warm start).
  virtual void guess(const View2<double>& x) = 0;
  /// PCG on rhs() into x, in the columns' residual units `unit`, continuing the same solve when
  /// `again`; returns the iterations, sets the relative residual; throws when it misses.
  virtual int solve(const View2<double>& x, const ColumnScalars& unit, bool again,
                    double& residual) = 0;
  /// The stress sums of the velocities x(:, column) at `rate`, with the pair terms' virials
  /// where `pairs` is given.
  virtual StressParts stress(const View2<double>& x, int column, double rate,
                             const PairVirials* pairs) = 0;
};

}  // namespace shearjam
