// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file EvaluationFiles.hpp
/// One velocity evaluation of a frozen configuration (`shearjam evaluate`): what it measured,
/// and its two files, evaluation.csv (per particle) and evaluation.json (the rest).
#include <filesystem>
#include <string>
#include <vector>

#include "sim/StepInfo.hpp"

namespace shearjam {

struct Evaluation {
  std::string inputJson;         ///< the resolved input (toJson)
  std::vector<double> radius;    ///< per particle [a]
  std::vector<double> position;  ///< 3 per particle [a]
  std::vector<double> velocity;  ///< 6 per particle, non-affine U − U∞, Ω − Ω∞ [run's units]
  double rate = 0;               ///< γ̇ [run's unit]
  double etaR = 0;               ///< σ_xy/(η0 γ̇), solvent included
  StressReport stress;           ///< particle stress by part [run's stress unit]
  int cgIterations = 0;
};

/// Writes DIR/evaluation.csv and DIR/evaluation.json (atomically); returns the csv's path.
std::filesystem::path writeEvaluation(const std::filesystem::path& dir, const Evaluation& e);

}  // namespace shearjam
