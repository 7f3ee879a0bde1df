// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file WarmStart.hpp
/// Where each PCG solve starts (solver.warm_start). "previous": from the last solution, which
/// the solve's View still holds. "extrapolate": from the line through the last two solutions,
/// at the new solve's time, x ← x + (x − x_prev)(at − t_last)/(t_last − t_prev), the ratio
/// clamped at 2 (a step that grows sharply between solves would otherwise extrapolate far).
#include <array>
#include <vector>

#include "config/Params.hpp"
#include "core/Spaces.hpp"

namespace shearjam {

class WarmStart {
 public:
  explicit WarmStart(choice::WarmStart rule)
      : extrapolate_(rule == choice::WarmStart::Extrapolate) {}

  /// x holds the last solution; makes it the initial guess of a solve at time `at`.
  void guess(const View2<double>& x, double at);
  /// A solve at time `at` has converged (its solution in the View guess() was given).
  void solved(double at);
  /// Back to the start of a step that is redone: the last solution is the one at `at` (the
  /// step's first, restored by the caller), and nothing before it is kept.
  void restart(double at);

  /// What it carries between steps (for checkpoints): solutions held (0, 1 or 2), the times
  /// of the solve before the last and of the last, and (2 held) the solution before the last.
  struct History {
    int held = 0;
    std::array<double, 2> times{};
    std::vector<double> previous;
  };
  History history() const;
  /// `x`: the View the solves use (its shape).
  void setHistory(const History& h, const View2<double>& x);

 private:
  bool extrapolate_;
  View2<double> previous_;  ///< the solution of the solve before the last
  double previousTime_ = 0, lastTime_ = 0;
  int held_ = 0;
};

}  // namespace shearjam
