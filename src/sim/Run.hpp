#pragma once
/// \file Run.hpp
/// A whole run: initial configuration, time stepping to run.strain, series.csv every
/// run.output_strain, summary.json at the end (INTERFACE.md §Output directory).
#include <string>

#include "config/Params.hpp"

namespace shearjam {

struct RunSummary {
  double eta_r = 0, eta_r_err = 0;
  double N1 = 0, N2 = 0, pressure = 0, Z = 0, frictionalFraction = 0;
  double shearRate = 0, shearRateErr = 0;  ///< ⟨γ̇⟩ in the run's rate unit
  bool jammed = false;                     ///< stress control: stopped as shear-jammed
  double strainAveraged = 0;
  long steps = 0;
  double wallSeconds = 0, cgIterationsMean = 0, maxOverlap = 0;
};

/// Runs into `dir` (created); returns the summary that summary.json holds.
RunSummary runSimulation(const Params& params, const std::string& dir);

}  // namespace shearjam
