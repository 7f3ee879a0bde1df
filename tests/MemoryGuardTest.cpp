// SPDX-License-Identifier: BSD-3-Clause
// The memory guard: the estimate against the live Kokkos allocations of a real packing and run
// (counted through Kokkos' allocation hooks) and against the resident memory measured at
// N = 108000, and the command line refusing N = 10^8 at once with the figures.
#include <gtest/gtest.h>

#include <Kokkos_Core.hpp>
#include <chrono>
#include <filesystem>
#include <map>
#include <string>

#include "Shell.hpp"
#include "TestSystems.hpp"
#include "sim/MemoryGuard.hpp"
#include "sim/Simulation.hpp"

using namespace shearjam;
namespace fs = std::filesystem;

namespace {

/// The live bytes of Kokkos allocations (any memory space) and their peak, while installed.
struct AllocationMeter {
  static inline std::map<const void*, std::uint64_t> live;
  static inline double bytes = 0, peak = 0;
  static void allocated(const Kokkos::Tools::SpaceHandle, const char*, const void* p,
                        const std::uint64_t size) {
    live[p] = size;
    bytes += static_cast<double>(size);
    peak = std::max(peak, bytes);
  }
  static void freed(const Kokkos::Tools::SpaceHandle, const char*, const void* p, std::uint64_t) {
    const auto it = live.find(p);
    if (it == live.end()) return;  // allocated before the meter was installed
    bytes -= static_cast<double>(it->second);
    live.erase(it);
  }
  AllocationMeter() {
    live.clear(), bytes = peak = 0;
    Kokkos::Tools::Experimental::set_allocate_data_callback(allocated);
    Kokkos::Tools::Experimental::set_deallocate_data_callback(freed);
  }
  ~AllocationMeter() {
    Kokkos::Tools::Experimental::set_allocate_data_callback(nullptr);
    Kokkos::Tools::Experimental::set_deallocate_data_callback(nullptr);
  }
};

/// Bytes of the host copy of a state (what a checkpoint or frame holds besides the Views).
double hostCopyBytes(const SimulationState& s) {
  double b = 0;
  auto add = [&](const auto& v) { b += static_cast<double>(v.size() * sizeof(v[0])); };
  add(s.x), add(s.radius), add(s.offsets), add(s.neighbors), add(s.xi), add(s.psi), add(s.flags);
  add(s.W), add(s.parts), add(s.displacement), add(s.previousSolution), add(s.pivotInverse);
  add(s.pivots);
  return b;
}

}  // namespace

namespace {
Params paramsOf(std::int64_t N, double phi) {
  Params p;
  p.system.N = N, p.system.phi = phi;
  return p;
}

/// The three kinds of step state: Euler's none, the midpoint's step start, and rkc's (the
/// default) step start, stages and what a redone step restarts from.
void useScheme(Params& p, const std::string& method) {
  const choice::Method m = *choice::parse<choice::Method>(method);
  if (m != choice::Method::Rkc) test::displacementSteps(p, m);
}
}  // namespace

// The estimate against what a packing and a frictional stress-controlled run allocate: the peak
// of the live Views, and the host copy of the state. Measured at volume fractions between the
// two the constants were fitted at (0.45, 0.58), the estimate must cover both, by at most 25%,
// for each scheme.
TEST(MemoryGuard, EstimateCoversTheLiveAllocationsOfAPackingAndARun) {
  const std::int64_t N = 1000;
  for (const std::string method : {"euler", "midpoint", "rkc"}) {
    for (const double phi : {0.50, 0.55}) {
      Params p = paramsOf(N, phi);
      useScheme(p, method);
      p.physics.mu_s = 1, p.physics.mu_r = 0.5;
      p.shear.control = choice::Control::Stress, p.shear.stress = 10;
      // rkc's long first steps under "free" reach the run's peak within three steps (measured
      // at φ = 0.50: 8311 B/particle; under "bounded", whose first steps are short, 5870).
      p.integrator.spring_onset = choice::SpringOnset::Free;
      double views = 0, copy = 0;
      {
        AllocationMeter meter;
        Simulation sim(p, generatePacking(p.system));
        for (int k = 0; k < 3; ++k) sim.step();  // every array exists after two steps
        copy = hostCopyBytes(sim.state());
        views = AllocationMeter::peak;
      }
      const MemoryNeed gpu = estimateMemory(p, true), cpu = estimateMemory(p, false);
      const double n = static_cast<double>(N);
      std::printf(
          "%s, phi %.2f: peak live Views %.0f B/particle, host state copy %.0f B/particle\n",
          method.c_str(), phi, views / n, copy / n);
      EXPECT_GE(gpu.device, views) << method << ", phi " << phi;
      EXPECT_LE(gpu.device, 1.25 * views) << method << ", phi " << phi;
      EXPECT_GE(gpu.host, copy) << method << ", phi " << phi;
      EXPECT_DOUBLE_EQ(cpu.host, gpu.host + gpu.device);
      EXPECT_EQ(cpu.device, 0);
    }
  }
}

// Against the peak resident memory measured at N = 108000, phi = 0.50 (perf/NOTES.md, eighth
// session: the reference case, midpoint steps; 6.7 kB per particle, 0.72 GB), which the
// constants were not fitted to: covered, by at most 25% as above.
TEST(MemoryGuard, EstimateCoversTheMeasuredResidentMemoryAtALargeN) {
  const double measured = 0.72e9;
  Params p = paramsOf(108000, 0.50);
  useScheme(p, "midpoint");
  const double estimate = estimateMemory(p, false).host;
  EXPECT_GE(estimate, measured);
  EXPECT_LE(estimate, 1.25 * measured);
}

TEST(MemoryGuard, RefusesWhatCannotFitUnlessIgnored) {
  const MemoryFree free = freeMemory(false);
  ASSERT_GT(free.host, 0) << "MemAvailable must be readable here";
  Params p;
  p.system.N = 100000000;
  if (estimateMemory(p, false).host < free.host) GTEST_SKIP() << "a machine that fits it";
  try {
    requireMemoryFor(p, "big.toml", false);
    ADD_FAILURE() << "N = 1e8 was not refused";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("big.toml: system.N = 100000000 needs about"), std::string::npos) << m;
    EXPECT_NE(m.find("GB of host memory, more than the"), std::string::npos) << m;
    EXPECT_NE(m.find("--ignore-memory"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(requireMemoryFor(p, "big.toml", true));
  p.system.N = 500;
  EXPECT_NO_THROW(requireMemoryFor(p, "small.toml", false));
}

// The command line: refused before anything is allocated or written (a started run would spend
// minutes in the packing alone).
TEST(MemoryGuard, CommandLineRefusesAHundredMillionParticlesAtOnce) {
  if (estimateMemory(paramsOf(100000000, 0.45), false).host < freeMemory(false).host)
    GTEST_SKIP() << "a machine that fits it";
  const fs::path dir = test::scratchDir("memory_guard");
  const std::string input = std::string(SHEARJAM_SOURCE_DIR) + "/inputs/quickstart.toml";
  const auto start = std::chrono::steady_clock::now();
  const test::Outcome o =
      test::shell("run " + input + " --set system.N=100000000 --out " + (dir / "run").string());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("error: " + input + ": system.N = 100000000 needs about"),
            std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("free; lower system.N, or pass --ignore-memory"), std::string::npos)
      << o.output;
  EXPECT_FALSE(fs::exists(dir / "run")) << "nothing written";
  EXPECT_LT(seconds, 20) << "refused before the start, not after minutes of packing";
  const test::Outcome init =
      test::shell("init " + input + " --set system.N=100000000 --out " + (dir / "init").string());
  EXPECT_EQ(init.status, 1) << init.output;
  EXPECT_NE(init.output.find("needs about"), std::string::npos) << init.output;
}
