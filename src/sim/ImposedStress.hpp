// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ImposedStress.hpp
/// shear.control = "stress": the shear rate that holds the imposed σ_xy, found with the
/// velocities in one solve of two right-hand sides (docs/model.md §Velocities). Column A is the
/// unit-rate forcing, column B the repulsive and contact forces at rest; σ_xy is linear in γ̇,
/// σ = γ̇ (σ_A + η0) + σ_B, so γ̇ = (σ − σ_B)/(σ_A + η0) holds the imposed stress exactly.
#include "core/ColumnSums.hpp"
#include "observables/Stress.hpp"
#include "sim/VelocitySolve.hpp"

namespace shearjam {

class ImposedStress {
 public:
  /// Rate control: not active.
  ImposedStress() = default;
  /// `target`: the imposed σ_xy; `jamRate`: σ/(η0 η_jam); `rows`: 6N; all internal units.
  ImposedStress(double target, double jamRate, int rows);

  bool active() const { return active_; }
  /// σ/(η0 η_jam): the rate of a suspension at the jamming viscosity (0 when not active).
  double jamRate() const { return jamRate_; }
  /// |Δγ̇| of the last evaluation (the expected change of the next one's solve); −1 before
  /// the first. Carried by checkpoints and by a step's redo.
  double rateChange() const { return rateChange_; }
  void setRateChange(double change) { rateChange_ = change; }
  /// Velocities of columns A (unit rate) and B: the solve's initial guess and its result.
  const View2<double>& columns() const { return columns_; }
  /// A step's start: kept to redo the step from, and restored.
  void keepStart();
  void restoreStart();

  struct Solved {
    StressParts stress;  ///< of the velocities W at the rate found (sums, not divided by V)
    int cgIterations = 0;
    double cgResidual = 0;             ///< of W = γ̇ U_A + U_B, relative to its right-hand side
    double rateIndependentStress = 0;  ///< σ_B (internal units)
    bool converged = true;             ///< false: kMaxSolvePasses solves missed `tolerance`
    int passes = 0;
  };
  /// Sets columns A and B of the engine's right-hand side and solves them for the rate that
  /// holds the target: `rate` in, the last rate (the base of the solve); out, the rate found.
  /// Writes W = γ̇ U_A + U_B.
  Solved solve(VelocitySolve& v, double& rate, double volume, double tolerance,
               const View2<double>& W);

  /// Solves per evaluation at most (the first with the last γ̇'s tolerance shares, then on
  /// from the result with the new γ̇'s).
  static constexpr int kMaxSolvePasses = 4;

 private:
  /// The next evaluation's |Δγ̇| is expected below this many times the last one's. Measured at
  /// N = 500 (perf/NOTES.md, sixth session): |Δγ̇|/γ̇ has median 0.9e−4 and 99th percentile
  /// 1.2e−3; margins 2, 10, 30 continued 17%, 7% and 2% of the solves, for 34.0, 38.4 and 41.3
  /// CG iterations per evaluation (both columns).
  static constexpr double kRateChangeMargin = 10;
  /// W₀'s share of the tolerance when it is solved around the last rate (the rest is A's; the
  /// plain split of a first evaluation gives each half). Column A then needs a few iterations
  /// more, W₀ about 2 fewer, and fewer solves go on for a new rate. 0.5 → 0.9 (perf/NOTES.md,
  /// eighth session): the larger column's iterations per solve 35.5 → 33.1 at N = 500 and
  /// 37.0 → 34.6 at N = 2000; continued solves 4.9% → 2.4% and 7.6% → 5.8%; the same time at
  /// N = 500 on 1 thread, 5–8% less on 2 (A's thread is idle anyway), and 3–18% less at 2000.
  static constexpr double kAroundRateShare = 0.9;

  bool active_ = false;
  double target_ = 0, jamRate_ = 0, rateChange_ = -1;
  View2<double> columns_, columnsAtStart_;
  HostSums gramSums_{"ImposedStress::gramSums", 3};
};

}  // namespace shearjam
