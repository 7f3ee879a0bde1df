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
#include "run/Summary.hpp"
#include "sim/Configuration.hpp"

namespace shearjam {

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

}  // namespace shearjam
