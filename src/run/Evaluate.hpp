// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Evaluate.hpp
/// The first velocity evaluation of an input's configuration, without a step: what two codes
/// (or two conventions) compare on a frozen configuration (docs/conventions.md).
#include "config/Params.hpp"
#include "io/EvaluationFiles.hpp"

namespace shearjam {

/// Builds the input's configuration (its file, or the generated packing), solves once.
Evaluation evaluateConfiguration(const Params& params);

}  // namespace shearjam
