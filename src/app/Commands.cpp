// SPDX-License-Identifier: BSD-3-Clause
#include "app/Commands.hpp"

#include <fmt/format.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "app/Plot.hpp"
#include "app/Scheduler.hpp"
#include "config/Params.hpp"
#include "config/Sweep.hpp"
#include "io/LfdemFile.hpp"
#include "io/TextFile.hpp"
#include "run/Evaluate.hpp"
#include "run/FlowCurve.hpp"
#include "run/Run.hpp"
#include "run/Sweep.hpp"
#include "sim/Configuration.hpp"
#include "sim/MemoryGuard.hpp"

namespace shearjam {
namespace fs = std::filesystem;

std::string defaultOutputDir(const std::string& input) {
  return (fs::path("runs") / fs::path(input).stem()).string();
}

namespace {
/// The run's directory (created; runSimulation writes the resolved input there). A directory
/// that holds a run (finished or interrupted) is refused unless --force (which clears that run
/// first) or --restart.
std::string prepareOutput(const RunOptions& o) {
  const std::string dir = o.out.empty() ? defaultOutputDir(o.input) : o.out;
  const std::string taken = o.restart.empty() ? runOutputIn(dir) : "";
  if (!taken.empty() && !o.force)
    throw InputError(fmt::format(
        "{}: holds a run ({}); continue it with --restart {}, overwrite it with --force, or "
        "choose another directory with --out",
        dir, taken, (fs::path(dir) / "checkpoint.h5").string()));
  if (!taken.empty()) removeRunOutputs(dir);
  fs::create_directories(dir);
  return dir;
}

/// --restart CHECKPOINT (or the directory holding checkpoint.h5): the run continues in the
/// checkpoint's directory; --out, if given, must name it.
std::string restartCheckpoint(RunOptions& o) {
  fs::path c(o.restart);
  if (fs::is_directory(c)) c /= "checkpoint.h5";
  if (!fs::exists(c)) throw InputError(fmt::format("--restart {}: no such checkpoint", c.string()));
  const fs::path dir = c.parent_path().empty() ? fs::path(".") : c.parent_path();
  if (!o.out.empty() && fs::weakly_canonical(o.out) != fs::weakly_canonical(dir))
    throw InputError(
        fmt::format("--restart {}: a run continues in its own directory {}; drop --out {}",
                    c.string(), dir.string(), o.out));
  o.out = dir.string();
  return c.string();
}

}  // namespace

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

void writeInput(const fs::path& path, const Params& p) {
  writeFileAtomically(path, toToml(p));
}

int runCommand(const RunOptions& options) {
  RunOptions o = options;
  const Params p = loadParams(o.input, o.overrides);
  requireMemoryFor(p, o.input, o.ignoreMemory);
  const std::string checkpoint = o.restart.empty() ? "" : restartCheckpoint(o);
  const std::string dir = prepareOutput(o);
  const RunSummary r = runSimulation(p, dir, checkpoint);
  std::cout << fmt::format(
                   "eta_r = {:.5g} +- {:.2g}{}  (shear rate {:.4g}, Z = {:.3f}, N1 = {:.4g}, "
                   "N2 = {:.4g}; averaged over strain {:.3g}; {} steps, {:.1f} s, "
                   "{:.1f} CG iterations/step)\n",
                   r.eta_r, r.eta_r_err, r.jammed ? " (shear-jammed)" : "", r.shearRate, r.Z, r.N1,
                   r.N2, r.strainAveraged, r.steps, r.wallSeconds, r.cgIterationsMean)
            << fmt::format("{} after a transient of strain {:.3g}{}: {}\n",
                           r.steady ? "steady" : "NOT STEADY", r.transientStrain,
                           r.transientAuto ? " (auto)" : "", r.steadyReason);
  // The history (eta_r, Z against strain, window and verdict): a picture, never a failure.
  if (drawPicture("run.png", "plot_run.py", {dir}))
    std::cout << fmt::format("picture: {}\n", fs::absolute(fs::path(dir) / "run.png").string());
  std::cout << fmt::format("output: {}\n", fs::absolute(dir).string());
  return 0;
}

int flowCurveCommand(const RunOptions& o, const std::vector<double>& stresses) {
  const Params p = loadParams(o.input, o.overrides);
  requireMemoryFor(p, o.input, o.ignoreMemory);
  for (double s : stresses)
    if (!(s > 0))
      throw InputError(
          fmt::format("flowcurve --stress {}: stresses must be > 0 (sigma/sigma0)", s));
  const std::string dir = o.out.empty() ? defaultOutputDir(o.input) : o.out;
  fs::create_directories(dir);
  writeInput(fs::path(dir) / "input.toml", p);
  const std::string csv = runFlowCurve(p, stresses, dir, o.force);
  std::ifstream in(csv);
  std::cout << in.rdbuf();
  // The plot (not fatal when it cannot be drawn: the table is the result).
  drawPicture("flowcurve.png", "plot_flowcurve.py", {csv});
  std::cout << fmt::format("output: {}\n", fs::absolute(dir).string());
  return 0;
}

int initCommand(const RunOptions& o) {
  const Params p = loadParams(o.input, o.overrides);
  requireMemoryFor(p, o.input, o.ignoreMemory);
  const std::string dir = prepareOutput(o);
  writeInput(fs::path(dir) / "input.toml", p);
  const Configuration c = initialConfiguration(p.system);
  const std::string path = (fs::path(dir) / "configuration.dat").string();
  writeLfDemConfiguration(path, c);
  std::cout << fmt::format(
                   "{} particles, box {:.4f} x {:.4f} x {:.4f} a, largest overlap {:.2e} a\n",
                   c.radius.extent(0), c.box.Lx, c.box.Ly, c.box.Lz, largestOverlap(c))
            << fmt::format("configuration: {}\n", fs::absolute(path).string());
  return 0;
}

int evaluateCommand(const RunOptions& o) {
  const Params p = loadParams(o.input, o.overrides);
  requireMemoryFor(p, o.input, o.ignoreMemory);
  const std::string dir = o.out.empty() ? defaultOutputDir(o.input) : o.out;
  fs::create_directories(dir);
  const Evaluation e = evaluateConfiguration(p);
  const fs::path csv = writeEvaluation(dir, e);
  std::cout << fmt::format("{} particles: shear rate {:.6g}, eta_r {:.6g} ({} CG iterations)\n",
                           e.radius.size(), e.rate, e.etaR, e.cgIterations)
            << fmt::format("output: {} and evaluation.json\n", fs::absolute(csv).string());
  return 0;
}

int sweepCommand(const std::string& sweepFile, const std::string& out, bool force, bool dryRun,
                 bool ignoreMemory) {
  const SweepPlan plan = readSweep(sweepFile);
  const std::string dir = out.empty() ? defaultOutputDir(sweepFile) : out;
  const int n = static_cast<int>(plan.points.size());
  if (dryRun) {
    for (const SweepPoint& point : plan.points) {
      const std::string taken = runOutputIn((fs::path(dir) / point.name()).string());
      std::cout << fmt::format("{}  {}\n", point.name(), taken.empty() ? "to run" : "has " + taken);
    }
    std::cout << fmt::format("{} points into {}\n", n, dir);
    if (fs::exists(dir))  // the table of what is there now (a sweep still running, or stopped)
      std::cout << fmt::format("table: {}\n", writeSweepTable(plan, dir));
    return 0;
  }
  auto pointParams = [&](const SweepPoint& point) {
    std::vector<std::string> overrides = plan.set;
    for (const auto& o : point.overrides()) overrides.push_back(o);
    return loadParams(plan.base, overrides);
  };
  for (const SweepPoint& point : plan.points)  // refused before any point starts
    requireMemoryFor(pointParams(point), fmt::format("{} point {}", sweepFile, point.name()),
                     ignoreMemory);
  fs::create_directories(dir);  // every rank: whoever starts first
  const fs::path copy = fs::path(dir) / "sweep.toml";
  if (!fs::exists(copy) || fs::weakly_canonical(copy) != fs::weakly_canonical(sweepFile))
    writeFileAtomically(copy, slurp(sweepFile));
  std::atomic<int> failed{0};
  const Ranks ranks = forEachItem(n, [&](int k) {
    const SweepPoint& point = plan.points[k];
    const Params p = pointParams(point);
    const std::string label = fmt::format("[{}/{}]", k + 1, n);
    try {
      if (runPoint(p, (fs::path(dir) / point.name()).string(), force, label) == PointStatus::Failed)
        ++failed;
    } catch (const Interrupted& e) {
      if (!launchedByMpi()) throw;
      // Under mpirun: this rank's point is checkpointed; leave now (mpirun stops the others,
      // whose signal handlers checkpoint theirs). Re-running the sweep resumes every point.
      std::cerr << "stopped: " << e.what() << '\n';
      std::_Exit(128 + e.signal());
    }
  });
  if (ranks.rank != 0) return failed > 0 ? 1 : 0;
  const std::string csv = writeSweepTable(plan, dir);
  std::cout << fmt::format("{} points: {}\n", n, fs::absolute(csv).string());
  if (failed > 0) {
    std::cerr << fmt::format("{} points failed on this rank (see their error.txt)\n",
                             failed.load());
    return 1;
  }
  return 0;
}

}  // namespace shearjam
