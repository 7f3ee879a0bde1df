// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Commands.hpp
/// The subcommands of the `shearjam` CLI (INTERFACE.md). Each returns the process exit status.
#include <filesystem>
#include <string>
#include <vector>

namespace shearjam {

struct Params;

struct RunOptions {
  std::string input;                   ///< INPUT.toml
  std::string out;                     ///< output directory ("" = runs/<input stem>)
  std::vector<std::string> overrides;  ///< --set section.key=value
  std::string restart;                 ///< --restart CHECKPOINT ("" = fresh run)
  bool force = false;                  ///< --force: overwrite a finished run
  bool ignoreMemory = false;           ///< --ignore-memory: start even if it cannot fit
};

int runCommand(const RunOptions& options);
int initCommand(const RunOptions& options);
/// The first velocity evaluation of INPUT's configuration (no step) into DIR/evaluation.csv
/// and DIR/evaluation.json; touches nothing else in DIR.
int evaluateCommand(const RunOptions& options);
/// Runs INPUT at each imposed stress into DIR/stress=<σ>/, writes DIR/flowcurve.csv and plots it.
int flowCurveCommand(const RunOptions& options, const std::vector<double>& stresses);
/// Runs every point of a sweep file into DIR/<point>/ (spread over MPI ranks under mpirun),
/// keeping finished points and resuming interrupted ones; writes DIR/sweep.csv. `dryRun`: only
/// list the points and what their directories hold, and rewrite DIR/sweep.csv from them.
/// Every point's memory is checked before the first starts, unless `ignoreMemory`.
int sweepCommand(const std::string& sweepFile, const std::string& out, bool force,
                 bool dryRun = false, bool ignoreMemory = false);

/// Writes the resolved input (atomically: a reader never sees half a file).
void writeInput(const std::filesystem::path& path, const Params& params);

/// The output directory for an input when --out is not given: runs/<stem of INPUT>.
std::string defaultOutputDir(const std::string& input);

}  // namespace shearjam
