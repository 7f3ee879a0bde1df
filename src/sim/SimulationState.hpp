// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file SimulationState.hpp
/// Everything a Simulation carries from one step to the next, as host arrays: what a checkpoint
/// stores so that a restart continues bit-identically (same thread count and backend).
/// The neighbor list is kept as built (not rebuilt at the restart), because its rebuild times and
/// entry order enter the sums; the PCG warm starts (W, and the stress-control columns) too.
#include <array>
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
  double kn = 0;                 ///< current k_n (k_t, k_r follow from the ratios)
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

}  // namespace shearjam
