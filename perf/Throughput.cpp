// SPDX-License-Identifier: BSD-3-Clause
// End-to-end throughput of the reference case (ReferenceCase.hpp): a start-up (or a steady-state
// checkpoint), then a timed window; prints a table row per case and writes JSON.
//   build/perf/shearjam_throughput [--N 500,2000] [--warmup 1.0] [--measure 0.2]
//       [--from RUN/checkpoint.h5,...] [--mu-r 0 (fresh packings)] [--method midpoint|euler]
//       [--preconditioner auto|block_jacobi|sgs|dilu] [--sweep-order auto|colors|domains]
//       [--pcg auto|eisenstat|plain] [--warm-start extrapolate|previous]
//       [--columns auto|fused|sequential|threads] [--tile K]
//       [--settle S] [--json FILE]
// --from times from a checkpoint of perf/reference.toml (strain >= 1: the steady state the issue
// asks for) instead of a fresh packing warmed up by --warmup. --tile K times the checkpoint's
// state tiled K × K × K (sim/Tiling.hpp: K³ N particles, contact springs reset), after --settle S
// untimed strain. Threads: OMP_NUM_THREADS. Around each timed window it prints the host threads'
// parallel ceiling (ParallelCeiling.hpp), the speed-up this machine allows at that moment.
#include <fmt/format.h>

#include <Kokkos_Core.hpp>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "ParallelCeiling.hpp"
#include "ReferenceCase.hpp"
#include "io/Checkpoint.hpp"
#include "sim/Simulation.hpp"
#include "sim/Tiling.hpp"
#include "sim/Version.hpp"

using namespace shearjam;

namespace {

struct Options {
  std::vector<int> sizes{500};
  std::vector<std::string> from;
  double warmup = 1.0, measure = 0.2, muR = 0, settle = 0;
  int tile = 1;
  std::string method = "midpoint", preconditioner = "auto", sweepOrder = "auto", pcg = "auto",
              warmStart = "extrapolate", columns = "auto", json;
};

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> items;
  std::stringstream s(list);
  for (std::string item; std::getline(s, item, ',');) items.push_back(item);
  return items;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string key = argv[k], value = argv[k + 1];
    if (key == "--N") {
      o.sizes.clear();
      for (const auto& item : split(value)) o.sizes.push_back(std::stoi(item));
    } else if (key == "--from") {
      o.from = split(value);
    } else if (key == "--warmup") {
      o.warmup = std::stod(value);
    } else if (key == "--measure") {
      o.measure = std::stod(value);
    } else if (key == "--mu-r") {
      o.muR = std::stod(value);
    } else if (key == "--method") {
      o.method = value;
    } else if (key == "--preconditioner") {
      o.preconditioner = value;
    } else if (key == "--sweep-order") {
      o.sweepOrder = value;
    } else if (key == "--tile") {
      o.tile = std::stoi(value);
    } else if (key == "--settle") {
      o.settle = std::stod(value);
    } else if (key == "--warm-start") {
      o.warmStart = value;
    } else if (key == "--columns") {
      o.columns = value;
    } else if (key == "--pcg") {
      o.pcg = value;
    } else if (key == "--json") {
      o.json = value;
    } else {
      std::cerr << "unknown option " << key << "\n";
      std::exit(1);
    }
    if (key == "--mu-r" && std::find(argv, argv + argc, std::string("--from")) != argv + argc) {
      std::cerr << "--mu-r is for fresh packings: with --from, mu_r is the checkpoint's\n";
      std::exit(1);
    }
  }
  return o;
}

/// Peak resident memory of this process [bytes] (Linux), 0 if unknown.
double peakResidentBytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return 1024.0 * std::stod(line.substr(6));
  return 0;
}

struct Result {
  int N = 0, classes = 0;
  std::string preconditioner, sweepOrder;
  bool split = false;
  long steps = 0;
  double seconds = 0, strain = 0, startStrain = 0, warmupSeconds = 0, bytes = 0;
  double muR = 0;  ///< the run's rolling friction (a checkpoint's own with --from)
  PhaseTimes phases;
  ParallelCeiling before, after;  ///< the host threads' ceiling around the timed window
};

void timeWindow(Simulation& sim, const Options& o, Result& r) {
  PhaseTimes phases;
  sim.timePhases(&phases);
  const double start = sim.strain();
  const long startSteps = sim.steps();
  Kokkos::fence();
  r.before = measureParallelCeiling();
  const auto t0 = std::chrono::steady_clock::now();
  while (sim.strain() < start + o.measure) sim.step();
  Kokkos::fence();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.after = measureParallelCeiling();
  sim.timePhases(nullptr);
  r.N = static_cast<int>(sim.configuration().radius.extent(0));
  r.steps = sim.steps() - startSteps;
  r.strain = sim.strain() - start;
  r.startStrain = start;
  r.phases = phases;
  r.classes = sim.preconditioner().classes();
  r.sweepOrder = fmt::format("classes ({} domains), columns {}", sim.preconditioner().domains(),
                             Preconditioner::name(sim.preconditioner().columnSolve()));
  r.preconditioner = Preconditioner::name(sim.preconditioner().kind());
  r.split = sim.preconditioner().split();
  r.bytes = peakResidentBytes();
}

/// The method and solver choices of the command line, checked as input keys are.
void setChoices(const Options& o, Params& p) {
  applyOverride(p, "integrator.method=" + o.method);
  applyOverride(p, "solver.preconditioner=" + o.preconditioner);
  applyOverride(p, "solver.sweep_order=" + o.sweepOrder);
  applyOverride(p, "solver.pcg=" + o.pcg);
  applyOverride(p, "solver.warm_start=" + o.warmStart);
  applyOverride(p, "solver.columns=" + o.columns);
}

Result fresh(int N, const Options& o) {
  Params p = referenceParams(N, o.muR);
  setChoices(o, p);
  Simulation sim(p, generatePacking(p.system));
  const auto t0 = std::chrono::steady_clock::now();
  while (sim.strain() < o.warmup) sim.step();
  Result r;
  r.muR = p.physics.mu_r;
  r.warmupSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  timeWindow(sim, o, r);
  return r;
}

Result fromCheckpoint(const std::string& path, const Options& o) {
  const Checkpoint c = readCheckpoint(path);
  Params p = parseParams(c.input, path);
  setChoices(o, p);
  const SimulationState state = tiled(c.sim, o.tile);
  p.system.N = state.particles();
  Simulation sim(p, configurationOf(state));
  sim.restore(state);
  const double start = sim.strain();
  while (sim.strain() < start + o.settle) sim.step();
  Result r;
  r.muR = p.physics.mu_r;
  timeWindow(sim, o, r);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  setenv("OMP_PROC_BIND", "false", 0);
  Kokkos::ScopeGuard kokkos(argc, argv);
  const Options o = parse(argc, argv);
  const int threads = hostConcurrency();
  std::cout << fmt::format(
      "reference case: phi 0.50, sigma/sigma0 10, mu_s 1, mu_r {}, {}, preconditioner {}; {} "
      "on {} threads; {}, timed over strain {:g}\n",
      o.from.empty() ? fmt::format("{:g}", o.muR) : "of each checkpoint", o.method,
      o.preconditioner, backendName(), threads,
      o.from.empty() ? fmt::format("warm-up to strain {:g}", o.warmup) : "from checkpoints",
      o.measure);
  std::cout << fmt::format("{:>7} {:>9} {:>10} {:>8} {:>14} {:>8} {:>9} {:>10} {:>9}\n", "N",
                           "from", "s/strain", "steps", "particle-st/s", "CG/step", "CG/solve",
                           "CG it/s", "MB/1k p");
  std::vector<Result> results;
  if (o.from.empty())
    for (int N : o.sizes) results.push_back(fresh(N, o));
  else
    for (const auto& path : o.from) results.push_back(fromCheckpoint(path, o));
  std::string json = "[\n";
  for (size_t k = 0; k < results.size(); ++k) {
    const Result& r = results[k];
    const double perStrain = r.seconds / r.strain, stepsPerStrain = r.steps / r.strain;
    const double particleSteps = r.N * r.steps / r.seconds;
    const double cgPerStep = static_cast<double>(r.phases.iterations) / r.steps;
    const double cgPerSolve = static_cast<double>(r.phases.iterations) / r.phases.solves;
    const double cgPerSecond = r.phases.iterations / r.seconds;
    std::cout << fmt::format(
        "{:>7} {:>9.3f} {:>10.1f} {:>8.0f} {:>14.3g} {:>8.1f} {:>9.1f} {:>10.0f} {:>9.1f}\n", r.N,
        r.startStrain, perStrain, stepsPerStrain, particleSteps, cgPerStep, cgPerSolve, cgPerSecond,
        r.bytes / r.N * 1e-3);
    std::string shares;
    std::cout << "        time shares:";
    for (int p = 0; p < static_cast<int>(Phase::count); ++p) {
      const double share = r.phases.seconds[p] / r.seconds;
      std::cout << fmt::format(" {} {:.1f}%", phaseName(static_cast<Phase>(p)), 100 * share);
      shares +=
          fmt::format("{}\"{}\": {:.4g}", p ? ", " : "", phaseName(static_cast<Phase>(p)), share);
    }
    std::cout << fmt::format(" other {:.1f}%; {}{}, {} {}; {} solves continued for a new rate\n",
                             100 * (1 - r.phases.total() / r.seconds), r.preconditioner,
                             r.split ? " (Eisenstat)" : "", r.classes, r.sweepOrder,
                             r.phases.resolves)
              << std::flush;
    std::cout << fmt::format(
        "        parallel ceiling on {} threads (before, after): {:.2f}, {:.2f}x balanced; {:.2f}, "
        "{:.2f}x shared out; thread 0 alone {:.0f}, {:.0f} GFLOP/s, {:.1f}, {:.1f} ns per cache "
        "load, {:.1f}, {:.1f} GB/s stream ({:.1f}, {:.1f} GB/s on all threads), "
        "{:.0f}, {:.0f} ns per handoff between threads\n",
        threads, r.before.balanced, r.after.balanced, r.before.dynamic, r.after.dynamic,
        r.before.gflops, r.after.gflops, r.before.nsPerLoad, r.after.nsPerLoad,
        r.before.streamAlone, r.after.streamAlone, r.before.streamTogether, r.after.streamTogether,
        r.before.nsPerHandoff, r.after.nsPerHandoff);
    const auto around = [&](double ParallelCeiling::*speed) {  // [before, after] the window
      return fmt::format("[{:.4g}, {:.4g}]", r.before.*speed, r.after.*speed);
    };
    json += fmt::format(
        "  {{\"N\": {}, \"threads\": {}, \"backend\": \"{}\", \"method\": \"{}\", \"mu_r\": {}, "
        "\"preconditioner\": \"{}\", \"eisenstat\": {}, \"sweep_order\": \"{}\", \"classes\": {}, "
        "\"start_strain\": {:.6g}, "
        "\"seconds_per_strain\": {:.6g}, \"steps_per_strain\": {:.6g}, "
        "\"particle_steps_per_second\": {:.6g}, \"cg_iterations_per_step\": {:.6g}, "
        "\"cg_iterations_per_solve\": {:.6g}, \"cg_iterations_per_second\": {:.6g}, "
        "\"continued_solves\": {}, \"parallel_ceiling_balanced\": {}, "
        "\"parallel_ceiling_shared_out\": {}, \"gflops_alone\": {}, "
        "\"ns_per_cache_load_alone\": {}, \"stream_gb_per_s_alone\": {}, "
        "\"stream_gb_per_s_all_threads\": {}, \"ns_per_handoff\": {}, "
        "\"peak_resident_bytes_per_particle\": {:.6g}, \"measured_strain\": {:.6g}, "
        "\"time_shares\": {{{}}}}}{}\n",
        r.N, threads, backendName(), o.method, r.muR, r.preconditioner, r.split, r.sweepOrder,
        r.classes, r.startStrain, perStrain, stepsPerStrain, particleSteps, cgPerStep, cgPerSolve,
        cgPerSecond, r.phases.resolves, around(&ParallelCeiling::balanced),
        around(&ParallelCeiling::dynamic), around(&ParallelCeiling::gflops),
        around(&ParallelCeiling::nsPerLoad), around(&ParallelCeiling::streamAlone),
        around(&ParallelCeiling::streamTogether), around(&ParallelCeiling::nsPerHandoff),
        r.bytes / r.N, r.strain, shares, k + 1 < results.size() ? "," : "");
  }
  json += "]\n";
  if (!o.json.empty()) std::ofstream(o.json) << json;
  return 0;
}
