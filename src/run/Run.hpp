// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Run.hpp
/// A whole run: initial configuration (or a checkpoint), time stepping to run.strain, series.csv
/// and a trajectory frame every run.output_strain, checkpoint.h5 every run.checkpoint_strain, at
/// the end and on SIGINT/SIGTERM, summary.json at the end (INTERFACE.md §Output directory).
#include <stdexcept>
#include <string>
#include <vector>

#include "config/Params.hpp"
#include "core/Vec3.hpp"
#include "sim/Configuration.hpp"
#include "sim/RedoDiagnosis.hpp"

namespace shearjam {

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
  Sym3 hydro, repulsion, contact;  ///< mean particle stress by part over the window
  bool jammed = false;             ///< stress control: stopped as shear-jammed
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

/// SIGINT or SIGTERM stopped the run after a checkpoint was written.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(const std::string& what, int signal, const std::string& checkpoint)
      : std::runtime_error(what), signal_(signal), checkpoint_(checkpoint) {}
  int signal() const { return signal_; }
  const std::string& checkpoint() const { return checkpoint_; }

 private:
  int signal_;
  std::string checkpoint_;
};

/// The starting configuration: generated (system.configuration = ""), an LF_DEM text file, or
/// the state in one of our checkpoint .h5 files.
Configuration initialConfiguration(const Params::System& system);

/// Runs into `dir` (created); with `checkpoint`, continues the run it holds (appending to the
/// series and trajectory in `dir`). Returns the summary that summary.json holds.
RunSummary runSimulation(const Params& params, const std::string& dir,
                         const std::string& checkpoint = "");

/// The first file of a run found in `dir` (summary, series, trajectory, checkpoint, ...), or ""
/// when `dir` holds none.
std::string runOutputIn(const std::string& dir);
/// Removes every file a run writes from `dir` (a fresh run with --force).
void removeRunOutputs(const std::string& dir);

/// The checkpoint's input must equal `params` except run.strain and run.checkpoint_strain;
/// throws InputError naming the first key that differs.
void requireSameInput(const Params& params, const std::string& checkpointInput,
                      const std::string& checkpointPath);

}  // namespace shearjam
