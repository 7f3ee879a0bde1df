// SPDX-License-Identifier: BSD-3-Clause
// Bit-level fingerprints of short runs, one per integrator, step rule, control mode, friction
// type, preconditioner and convention (issue 33: "proof that nothing changed"): a refactoring
// that keeps every hash kept every bit of every step. The hashes hold for one build (compiler,
// flags, CPU features, Kokkos backend) and thread count; on any other build the test skips and
// says so. A change meant to move the numbers records them again:
//   SHEARJAM_RECORD_HASHES=tests/data/regression_hashes.txt OMP_NUM_THREADS=1 (then 2)
//     build/tests/shearjam_tests --gtest_filter='RegressionHash.*'        (one command line)
// (the old lines of this build are replaced; say in the commit why the numbers moved).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "KokkosCompat.hpp"
#include "sim/Configuration.hpp"
#include "sim/Simulation.hpp"

using namespace shearjam;

namespace {
const std::string kHashes = SHEARJAM_SOURCE_DIR "/tests/data/regression_hashes.txt";

/// What the floating-point results depend on besides the code: compiler, optimization, the
/// instruction set the build may contract into (FMA) or vectorize for, sanitizers, Kokkos.
std::string buildFingerprint() {
  std::ostringstream s;
  s << __VERSION__ << " [" << SHEARJAM_BUILD_FLAGS << "]";
#ifdef __OPTIMIZE__
  s << " O";
#endif
#ifdef __FMA__
  s << " fma";
#endif
#ifdef __AVX2__
  s << " avx2";
#endif
#ifdef __AVX512F__
  s << " avx512f";
#endif
#if defined(__SANITIZE_ADDRESS__)
  s << " asan";
#endif
  s << " kokkos " << kokkosVersionNumber() << ' ' << ExecSpace::name();
  return s.str();
}

/// FNV-1a over the bytes of doubles.
struct Hash {
  std::uint64_t h = 1469598103934665603ull;
  void add(double v) {
    unsigned char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    for (unsigned char c : b) h = (h ^ c) * 1099511628211ull;
  }
  void add(const Sym3& s) {
    for (double v : {s.xx, s.yy, s.zz, s.xy, s.xz, s.yz}) add(v);
  }
};

/// A small frictional suspension (N = 100, φ = 0.45), stepped to strain 0.02.
Params base() {
  Params p;
  p.system.N = 100;
  p.system.phi = 0.45;
  p.shear.control = choice::Control::Stress;
  p.shear.stress = 10;
  p.physics.mu_s = 1;
  p.physics.kn = 1e4;
  return p;
}

const std::map<std::string, std::function<void(Params&)>>& cases() {
  static const std::map<std::string, std::function<void(Params&)>> c = {
      {"euler_displacement_rate_frictionless",
       [](Params& p) {
         p.integrator.method = choice::Method::Euler,
         p.integrator.step = choice::StepRule::Displacement;
         p.integrator.disp_max = 1e-3;
         p.shear.control = choice::Control::Rate, p.physics.F0 = 0, p.physics.mu_s = 0;
       }},
      {"midpoint_displacement_stress_sliding",
       [](Params& p) {
         p.integrator.method = choice::Method::Midpoint,
         p.integrator.step = choice::StepRule::Displacement;
         p.integrator.disp_max = 1e-3;
       }},
      {"midpoint_error_stress_rolling",
       [](Params& p) { p.integrator.method = choice::Method::Midpoint, p.physics.mu_r = 0.5; }},
      {"rkc_auto_stress_rolling", [](Params& p) { p.physics.mu_r = 0.5; }},
      // error_model "smooth", the default until session 30 (then rkc_auto_stress_rolling's hash)
      {"rkc_auto_stress_rolling_smooth",
       [](Params& p) {
         p.physics.mu_r = 0.5, p.integrator.error_model = choice::ErrorModel::Smooth;
       }},
      {"rkc_6_rate_infinite_sliding",
       [](Params& p) {
         p.integrator.stages = 6;
         p.shear.control = choice::Control::Rate, p.physics.F0 = 0, p.physics.mu_s = kInfinity;
       }},
      {"rkc_auto_kn_auto_critical_load",
       [](Params& p) { p.physics.kn = 0, p.physics.critical_load = 0.5; }},
      {"block_jacobi",
       [](Params& p) { p.solver.preconditioner = choice::Preconditioner::BlockJacobi; }},
      {"dilu", [](Params& p) { p.solver.preconditioner = choice::Preconditioner::Dilu; }},
      // (presetConventions: the field alone changes nothing; until session 29 this case ran the
      // default model, with rkc_auto_stress_rolling's hash)
      {"lfdem_conventions_rolling",
       [](Params& p) {
         p.physics.conventions = choice::Conventions::Lfdem, p.physics.mu_r = 0.5;
         presetConventions(p);
       }},
  };
  return c;
}

/// Every step's rate, dt, stress by part and CG count, and the final positions and velocities.
std::string fingerprintOf(const Params& p) {
  Simulation sim(p, generatePacking(p.system));
  Hash h;
  while (sim.strain() < 0.02) {
    const StepInfo s = sim.step();
    h.add(s.rate), h.add(s.dt), h.add(s.cgIterations);
    h.add(s.stress.part[kHydro]), h.add(s.stress.part[kRepulsion]), h.add(s.stress.part[kContact]);
  }
  const SimulationState st = sim.state();
  for (double v : st.x) h.add(v);
  for (double v : st.W) h.add(v);
  h.add(static_cast<double>(st.steps)), h.add(static_cast<double>(st.rejectedSteps));
  std::ostringstream s;
  s << std::hex << h.h;
  return s.str();
}

std::string key(const std::string& name) {
  return buildFingerprint() + " | threads " + std::to_string(ExecSpace().concurrency()) + " | " +
         name;
}

std::map<std::string, std::string> recorded() {
  std::map<std::string, std::string> m;
  std::ifstream in(kHashes);
  std::string line;
  while (std::getline(in, line)) {
    const auto bar = line.rfind(" = ");
    if (line.empty() || line[0] == '#' || bar == std::string::npos) continue;
    m[line.substr(0, bar)] = line.substr(bar + 3);
  }
  return m;
}
}  // namespace

TEST(RegressionHash, ShortRunsMatchTheirRecordedBits) {
  const char* record = std::getenv("SHEARJAM_RECORD_HASHES");
  const auto want = recorded();
  const std::string first = key(cases().begin()->first);
  if (!record && !want.count(first))  // before any run: a sanitized build would take minutes
    GTEST_SKIP() << "no hashes recorded for this build and thread count (" << first
                 << "); they are checked only where recorded";
  std::map<std::string, std::string> now;
  for (const auto& [name, edit] : cases()) {
    Params p = base();
    edit(p);
    validate(p, name);
    now[key(name)] = fingerprintOf(p);
  }
  if (record) {
    std::map<std::string, std::string> all = want;
    for (const auto& [k, v] : now) all[k] = v;
    std::ofstream out(record);
    out << "# tests/RegressionHashTest.cpp: build | threads | case = hash\n";
    for (const auto& [k, v] : all) out << k << " = " << v << '\n';
    std::cout << "recorded " << now.size() << " hashes into " << record << '\n';
    return;
  }
  for (const auto& [k, v] : now) {
    const auto it = want.find(k);
    ASSERT_NE(it, want.end()) << "no recorded hash for " << k;
    EXPECT_EQ(v, it->second) << k << ": the bits of this run changed";
  }
}
