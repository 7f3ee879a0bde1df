// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file SimulationState.hpp
/// Everything a Simulation carries from one step to the next, as host arrays: what a checkpoint
/// stores so that a restart continues bit-identically (same thread count and backend).
/// The neighbor list is kept as built (not rebuilt at the restart), because its rebuild times and
/// entry order enter the sums; the PCG warm starts (W, and the stress-control columns) too.
#include <array>
#include <string>
#include <type_traits>
#include <vector>

#include "core/Box.hpp"

namespace shearjam {

struct SimulationState {
  Box box;
  std::vector<double> x;       ///< N × 3, row-major
  std::vector<double> radius;  ///< N
  double strain = 0, time = 0, rate = 0;
  double rateChange = -1;  ///< stress control: |Δγ̇| of the last evaluation; −1 before the first
  long steps = 0;
  long evaluations = 0;    ///< velocity evaluations (solves) since the start; 0 in older states
  double nextStep = 0;     ///< integrator.step = "error": the dt proposed next; 0 = none yet
  long rejectedSteps = 0;  ///< integrator.step = "error": steps redone with a smaller dt
  std::vector<long> redoCauses;  ///< those by cause (RedoCause order); empty in older states
  double spectralRadius = 0;     ///< rkc, stages "auto": the last estimate; 0 = none yet
  double lastStepSlip = -1;  ///< slip_source "last_step": the last step's largest slip; −1 = none
  double kn = 0;             ///< current k_n (k_t, k_r follow from the ratios)
  double strainAtAdaptation = 0, overlapInWindow = -1e300;
  double driftSinceBuild = 0, strainSinceBuild = 0;
  int needBuild = 1;
  std::vector<int> offsets, neighbors;  ///< the CSR neighbor list
  std::vector<double> xi, psi;          ///< springs per list entry, entries × 3
  std::vector<int> flags;               ///< contact state per list entry
  std::vector<double> W;                ///< 6N: non-affine velocities of the last solve
  std::vector<double> parts;            ///< stress control: 6N × 2 (column-major), else empty
  std::vector<double> displacement;     ///< N × 3 (column-major) non-affine displacement
  /// Warm-start history: solutions held (0, 1 or 2), the times of the solve before the last and
  /// of the last, and the solution before the last (W's or parts' shape); 0 when absent.
  int solveHistory = 0;
  std::array<double, 2> solveTimes{};
  std::vector<double> previousSolution;
  /// The Gauss–Seidel/DILU factorization the next steps keep (solver.refactor_interval): D̃⁻¹
  /// and D̃ (empty unless split), N × 36 each as (position, row, column), and the layout of
  /// their sweep order (SymmetricGaussSeidel::layout); empty (and -1) when there is none.
  std::vector<double> pivotInverse, pivots;
  int pivotLayout = -1;

  int particles() const { return static_cast<int>(radius.size()); }
};

/// One dataset of a checkpoint: its component's group, its name, its columns (a matrix of
/// rows × columns, row-major; 1 for a vector or a scalar), and whether a file may lack it (the
/// value then keeps its default, which means "absent").
struct DatasetName {
  std::string group, name;
  int columns = 1;
  bool optional = false;
};

/// Every variable of `s` (a SimulationState, const or not) as a named dataset of its
/// component: the one list that the checkpoint's writer and reader both walk, so a new variable
/// is one line here. f(DatasetName, value&) with value a double, long, int, std::vector of
/// them or std::array<double, 2>.
template <class S, class F>
std::enable_if_t<std::is_same_v<std::decay_t<S>, SimulationState>> forEachDataset(S& s, F&& f) {
  f(DatasetName{"particles", "position", 3}, s.x);
  f(DatasetName{"particles", "radius"}, s.radius);
  f(DatasetName{"box", "Lx"}, s.box.Lx), f(DatasetName{"box", "Ly"}, s.box.Ly);
  f(DatasetName{"box", "Lz"}, s.box.Lz), f(DatasetName{"box", "offset"}, s.box.offset);
  f(DatasetName{"clock", "strain"}, s.strain), f(DatasetName{"clock", "time"}, s.time);
  f(DatasetName{"clock", "rate"}, s.rate), f(DatasetName{"clock", "rate_change"}, s.rateChange);
  f(DatasetName{"clock", "steps"}, s.steps);
  f(DatasetName{"clock", "velocity_evaluations"}, s.evaluations);
  f(DatasetName{"step_control", "next_step"}, s.nextStep);
  f(DatasetName{"step_control", "rejected_steps"}, s.rejectedSteps);
  f(DatasetName{"step_control", "redo_causes"}, s.redoCauses);
  f(DatasetName{"step_control", "spectral_radius"}, s.spectralRadius);
  f(DatasetName{"step_control", "last_step_slip", 1, true}, s.lastStepSlip);
  f(DatasetName{"stiffness", "kn"}, s.kn);
  f(DatasetName{"stiffness", "strain_at_adaptation"}, s.strainAtAdaptation);
  f(DatasetName{"stiffness", "overlap_in_window"}, s.overlapInWindow);
  f(DatasetName{"neighbors", "rebuild_due"}, s.needBuild);
  f(DatasetName{"neighbors", "drift_since_build"}, s.driftSinceBuild);
  f(DatasetName{"neighbors", "strain_since_build"}, s.strainSinceBuild);
  f(DatasetName{"neighbors", "offsets"}, s.offsets);
  f(DatasetName{"neighbors", "entries"}, s.neighbors);
  f(DatasetName{"contacts", "sliding_spring", 3}, s.xi);
  f(DatasetName{"contacts", "rolling_spring", 3}, s.psi);
  f(DatasetName{"contacts", "flags"}, s.flags);
  f(DatasetName{"velocities", "nonaffine"}, s.W);
  f(DatasetName{"velocities", "stress_control_columns"}, s.parts);
  f(DatasetName{"velocities", "nonaffine_displacement"}, s.displacement);
  f(DatasetName{"warm_start", "solutions_held"}, s.solveHistory);
  f(DatasetName{"warm_start", "solve_times"}, s.solveTimes);
  f(DatasetName{"warm_start", "previous_solution"}, s.previousSolution);
  f(DatasetName{"preconditioner", "pivot_inverse"}, s.pivotInverse);
  f(DatasetName{"preconditioner", "pivots"}, s.pivots);
  f(DatasetName{"preconditioner", "layout"}, s.pivotLayout);
}

}  // namespace shearjam
