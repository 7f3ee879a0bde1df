// End-to-end throughput of the reference case (ReferenceCase.hpp): start-up to a warm-up strain,
// then a timed window; prints a table row per N and writes JSON.
//   build/perf/shearjam_throughput [--N 500,2000] [--warmup 1.0] [--measure 0.2]
//                                  [--mu-r 0] [--method midpoint|euler] [--json FILE]
// Threads: OMP_NUM_THREADS (run once per thread count). Costs are steady-state: the timing
// starts after --warmup strain units.
#include <fmt/format.h>

#include <Kokkos_Core.hpp>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "ReferenceCase.hpp"
#include "app/Version.hpp"
#include "sim/Simulation.hpp"

using namespace shearjam;

namespace {

struct Options {
  std::vector<int> sizes{500};
  double warmup = 1.0, measure = 0.2, muR = 0;
  std::string method = "midpoint", json;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string key = argv[k], value = argv[k + 1];
    if (key == "--N") {
      o.sizes.clear();
      std::stringstream s(value);
      for (std::string item; std::getline(s, item, ',');) o.sizes.push_back(std::stoi(item));
    } else if (key == "--warmup") {
      o.warmup = std::stod(value);
    } else if (key == "--measure") {
      o.measure = std::stod(value);
    } else if (key == "--mu-r") {
      o.muR = std::stod(value);
    } else if (key == "--method") {
      o.method = value;
    } else if (key == "--json") {
      o.json = value;
    } else {
      std::cerr << "unknown option " << key << "\n";
      std::exit(1);
    }
  }
  return o;
}

struct Result {
  int N = 0;
  long steps = 0;
  double seconds = 0, strain = 0, cgPerStep = 0, warmupSeconds = 0;
};

Result measure(int N, const Options& o) {
  const Params p = referenceParams(N, o.muR, o.method);
  Simulation sim(p, generatePacking(p.system));
  const auto t0 = std::chrono::steady_clock::now();
  while (sim.strain() < o.warmup) sim.step();
  const auto t1 = std::chrono::steady_clock::now();
  const double start = sim.strain();
  const long startSteps = sim.steps();
  long cg = 0;
  while (sim.strain() < start + o.measure) cg += sim.step().cgIterations;
  Kokkos::fence();
  const auto t2 = std::chrono::steady_clock::now();
  Result r;
  r.N = N;
  r.steps = sim.steps() - startSteps;
  r.strain = sim.strain() - start;
  r.seconds = std::chrono::duration<double>(t2 - t1).count();
  r.warmupSeconds = std::chrono::duration<double>(t1 - t0).count();
  r.cgPerStep = static_cast<double>(cg) / r.steps;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  setenv("OMP_PROC_BIND", "false", 0);
  Kokkos::ScopeGuard kokkos(argc, argv);
  const Options o = parse(argc, argv);
  const int threads = hostConcurrency();
  std::cout << fmt::format(
                   "reference case: phi 0.50, sigma/sigma0 10, mu_s 1, mu_r {:g}, {}; {} "
                   "on {} threads; warm-up to strain {:g}, timed over {:g}\n",
                   o.muR, o.method, backendName(), threads, o.warmup, o.measure)
            << fmt::format("{:>7} {:>12} {:>12} {:>16} {:>12} {:>10}\n", "N", "s/strain",
                           "steps/strain", "particle-steps/s", "CG it/step", "warm-up s");
  std::string json = "[\n";
  for (size_t k = 0; k < o.sizes.size(); ++k) {
    const Result r = measure(o.sizes[k], o);
    const double perStrain = r.seconds / r.strain, stepsPerStrain = r.steps / r.strain;
    const double particleSteps = r.N * r.steps / r.seconds;
    std::cout << fmt::format("{:>7} {:>12.1f} {:>12.0f} {:>16.3g} {:>12.1f} {:>10.1f}\n", r.N,
                             perStrain, stepsPerStrain, particleSteps, r.cgPerStep, r.warmupSeconds)
              << std::flush;
    json += fmt::format(
        "  {{\"N\": {}, \"threads\": {}, \"backend\": \"{}\", \"method\": \"{}\", \"mu_r\": {}, "
        "\"seconds_per_strain\": {:.6g}, \"steps_per_strain\": {:.6g}, "
        "\"particle_steps_per_second\": {:.6g}, \"cg_iterations_per_step\": {:.6g}, "
        "\"measured_strain\": {:.6g}, \"warmup_strain\": {:g}}}{}\n",
        r.N, threads, backendName(), o.method, o.muR, perStrain, stepsPerStrain, particleSteps,
        r.cgPerStep, r.strain, o.warmup, k + 1 < o.sizes.size() ? "," : "");
  }
  json += "]\n";
  if (!o.json.empty()) std::ofstream(o.json) << json;
  return 0;
}
