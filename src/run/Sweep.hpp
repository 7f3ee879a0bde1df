// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Sweep.hpp
/// Running sweep points: each into its own directory, kept when finished, resumed from its
/// checkpoint when interrupted; and the table of every point's summary (sweep.csv).
#include <string>
#include <utility>
#include <vector>

#include "config/Params.hpp"
#include "config/Sweep.hpp"

namespace shearjam {

/// What became of a point.
enum class PointStatus { Kept, Resumed, Ran, Failed };

/// Runs `params` into `dir`: keeps a finished run (summary.json) unless `force` (or, with
/// run.strain_max, goes on with one that is not steady and has not reached it), resumes an
/// interrupted one from its checkpoint, else starts afresh. A failed run (bad physics, blow-up)
/// leaves error.txt and returns Failed, and stays failed until `force`; Interrupted
/// (SIGINT/SIGTERM) propagates.
PointStatus runPoint(const Params& params, const std::string& dir, bool force,
                     const std::string& label);

/// The top-level numbers of a summary.json, in file order (jammed as 0/1; strings, lists and
/// the input left out).
std::vector<std::pair<std::string, std::string>> summaryFields(const std::string& path);

/// DIR/sweep.csv: point, the varied keys, status (finished, jammed, failed, missing), then the
/// summary fields (wall-clock fields left out, so the table does not depend on the schedule).
std::string writeSweepTable(const SweepPlan& plan, const std::string& dir);

}  // namespace shearjam
