// SPDX-License-Identifier: BSD-3-Clause
// shearjam: the command-line driver. Thin: parse, initialize Kokkos, hand over to a command.
#include <CLI/CLI.hpp>
#include <Kokkos_Core.hpp>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "KokkosCompat.hpp"
#include "app/Commands.hpp"
#include "config/Params.hpp"
#include "run/Run.hpp"
#include "sim/Version.hpp"

int main(int argc, char* argv[]) {
  // Without OMP_PROC_BIND, Kokkos 3.4 warns on every start; unbound threads are the safe default
  // when several MPI ranks share a node. Users who want binding set it themselves.
  setenv("OMP_PROC_BIND", "false", 0);
  // --kokkos-* arguments go to Kokkos only (Kokkos 3.4 would also grab our --help), the thread
  // count spelled as this Kokkos reads it.
  std::vector<std::string> kokkosText;
  std::vector<char*> kokkosArgs{argv[0]}, ourArgs{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]).rfind("--kokkos-", 0) == 0)
      kokkosText.push_back(shearjam::kokkosArgument(argv[i]));
    else
      ourArgs.push_back(argv[i]);
  }
  for (std::string& a : kokkosText) kokkosArgs.push_back(a.data());
  int kokkosArgc = static_cast<int>(kokkosArgs.size());
  kokkosArgs.push_back(nullptr);
  Kokkos::ScopeGuard kokkos(kokkosArgc, kokkosArgs.data());

  CLI::App app{
      "shearjam: overdamped dense-suspension simulator (lubrication, repulsion, sliding and "
      "rolling friction) under Lees-Edwards shear at imposed rate or stress."};
  app.footer("Input keys (section.key, default, meaning, allowed values):\n" +
             shearjam::describeKeys() +
             "\nThreads: OMP_NUM_THREADS or --kokkos-threads=N (or --kokkos-num-threads=N). "
             "Exit status 0 on success, 1 on bad input or a failed run.");
  app.set_version_flag("--version", [] { return shearjam::versionText(); });
  app.require_subcommand(1);

  shearjam::RunOptions runOpts;
  auto* run = app.add_subcommand("run", "run one simulation");
  run->add_option("input", runOpts.input, "input file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--out", runOpts.out, "output directory (default runs/<input name>)");
  run->add_option("--set", runOpts.overrides, "override an input key: section.key=value")
      ->take_all();
  run->add_option("--restart", runOpts.restart, "continue from this checkpoint");
  run->add_flag("--force", runOpts.force, "overwrite a finished run in the output directory");
  run->add_flag("--ignore-memory", runOpts.ignoreMemory,
                "start even when the estimated memory exceeds what is free");

  shearjam::RunOptions initOpts;
  auto* init = app.add_subcommand("init", "build and write the initial configuration only");
  init->add_option("input", initOpts.input, "input file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  init->add_option("--out", initOpts.out, "output directory (default runs/<input name>)");
  init->add_option("--set", initOpts.overrides, "override an input key: section.key=value")
      ->take_all();
  init->add_flag("--ignore-memory", initOpts.ignoreMemory,
                 "start even when the estimated memory exceeds what is free");

  shearjam::RunOptions evalOpts;
  auto* evaluate = app.add_subcommand(
      "evaluate",
      "one velocity evaluation of the input's configuration, no step: evaluation.csv (velocities "
      "per particle) and evaluation.json (rate, eta_r, stress by part)");
  evaluate->add_option("input", evalOpts.input, "input file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  evaluate->add_option("--out", evalOpts.out, "output directory (default runs/<input name>)");
  evaluate->add_option("--set", evalOpts.overrides, "override an input key: section.key=value")
      ->take_all();
  evaluate->add_flag("--ignore-memory", evalOpts.ignoreMemory,
                     "start even when the estimated memory exceeds what is free");

  shearjam::RunOptions flowOpts;
  std::vector<double> stresses;
  auto* flow = app.add_subcommand("flowcurve",
                                  "stress-controlled runs at several sigma/sigma0 (one per "
                                  "directory), flowcurve.csv and flowcurve.png");
  flow->add_option("input", flowOpts.input, "input file (TOML, shear.control = \"stress\")")
      ->required()
      ->check(CLI::ExistingFile);
  flow->add_option("--stress", stresses, "imposed stresses sigma/sigma0, e.g. --stress 0.1 1 10")
      ->required()
      ->expected(1, 1000);
  flow->add_option("--out", flowOpts.out, "output directory (default runs/<input name>)");
  flow->add_option("--set", flowOpts.overrides, "override an input key: section.key=value")
      ->take_all();
  flow->add_flag("--force", flowOpts.force, "rerun points that already finished");
  flow->add_flag("--ignore-memory", flowOpts.ignoreMemory,
                 "start even when the estimated memory exceeds what is free");

  std::string sweepFile, sweepOut;
  auto* sweep = app.add_subcommand("sweep",
                                   "many runs from one sweep file; under mpirun, "
                                   "spread over ranks");
  sweep->add_option("sweep", sweepFile, "sweep file (TOML)")->required()->check(CLI::ExistingFile);
  sweep->add_option("--out", sweepOut, "output directory (default runs/<sweep name>)");
  bool sweepForce = false;
  sweep->add_flag("--force", sweepForce, "rerun points that finished or failed");
  bool sweepIgnoreMemory = false;
  sweep->add_flag("--ignore-memory", sweepIgnoreMemory,
                  "start even when a point's estimated memory exceeds what is free");
  bool sweepDry = false;
  sweep->add_flag(
      "--dry-run", sweepDry,
      "list the points (checks every one), rewrite DIR/sweep.csv from what is there, and exit");

  try {
    app.parse(static_cast<int>(ourArgs.size()), ourArgs.data());
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*run) return shearjam::runCommand(runOpts);
    if (*init) return shearjam::initCommand(initOpts);
    if (*evaluate) return shearjam::evaluateCommand(evalOpts);
    if (*flow) return shearjam::flowCurveCommand(flowOpts, stresses);
    if (*sweep)
      return shearjam::sweepCommand(sweepFile, sweepOut, sweepForce, sweepDry, sweepIgnoreMemory);
  } catch (const shearjam::Interrupted& e) {
    std::cerr << "stopped: " << e.what() << "\ncontinue with: shearjam run " << runOpts.input
              << " --restart " << e.checkpoint() << " (with the same --set options)\n";
    return 128 + e.signal();
  } catch (const shearjam::InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
