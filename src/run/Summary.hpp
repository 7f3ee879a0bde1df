// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Summary.hpp
/// A run's steady-state results: the means and errors over its averaging window, the steady
/// verdict, the counts, c(r)'s fit, and summary.json's text (INTERFACE.md §Output directory).
#include <string>
#include <vector>

#include "config/Params.hpp"
#include "core/Vec3.hpp"
#include "sim/RedoDiagnosis.hpp"
#include "sim/StepInfo.hpp"

namespace shearjam {

class Simulation;
struct RunState;

/// Steady-state results (the content of summary.json, in the run's units).
struct RunSummary {
  double eta_r = 0, eta_r_err = 0;
  int blockSize = 1, samples = 0;
  bool errConverged = false;
  double N1 = 0, N1_err = 0, N2 = 0, N2_err = 0, pressure = 0, pressure_err = 0;
  double Z = 0, Z_err = 0, frictionalFraction = 0, frictionalFraction_err = 0;
  /// Whether the blocking of each error above reached a plateau (as errConverged for η_r):
  /// false means the rows are correlated over more than the blocks could span, and the error
  /// is a lower bound.
  bool N1ErrConverged = false, N2ErrConverged = false, pressureErrConverged = false;
  bool ZErrConverged = false, frictionalFractionErrConverged = false;
  double stickingFraction = 0, rollingCappedFraction = 0;
  double shearRate = 0, shearRateErr = 0;  ///< ⟨γ̇⟩ in the run's rate unit
  double shearStress = 0;
  StressReport stress;  ///< mean particle stress by part over the window
  bool jammed = false;  ///< stress control: stopped as shear-jammed
  double strain = 0, strainAveraged = 0, kn = 0;
  long steps = 0;
  long rejectedSteps = 0;  ///< integrator.step = "error": steps redone smaller
  RedoCounts redoCauses;   ///< those by cause (sim/RedoDiagnosis.hpp)
  double wallSeconds = 0, cgIterationsMean = 0, maxOverlap = 0;
  /// Velocity evaluations (solves) since the start, and the CG iterations per evaluation.
  long evaluations = 0;
  double cgIterationsPerEvaluation = 0;
  /// Non-affine velocity correlation c = α exp(−r/ξ) over the steady state (ξ in a).
  double correlationLength = 0, correlationLengthErr = 0, correlationAlpha = 0;
  int correlationPoints = 0;
  std::vector<double> correlationSums, correlationCounts;  ///< c(r) bins over the window
  /// The verdict on the averaging window (sim/SteadyState.hpp) and the transient it follows.
  bool steady = false, transientAuto = false;
  std::string steadyReason;
  double drift = 0, transientStrain = 0;
};

/// Steady-state means and errors of a finished (or stopped) run, and whether it is steady.
RunSummary summarize(const Simulation& sim, const RunState& st, const Params& params,
                     double wallSeconds);

/// summary.json: every field of `r`, the rattler threshold used and the resolved input.
std::string summaryJson(const Params& params, const RunSummary& r, int rattlerThreshold);

}  // namespace shearjam
