// SPDX-License-Identifier: BSD-3-Clause
// Steady-state verdicts on synthetic series whose answer is known: stationary correlated noise
// is steady; a step or a drift inside the window is not; the detector finds a relaxation's end.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "Shell.hpp"
#include "sim/Statistics.hpp"
#include "sim/SteadyState.hpp"

using namespace shearjam;

namespace {

/// AR(1) noise of unit variance and lag-one correlation ρ (a run's rows: ~3 rows per decorrelation
/// at ρ = 0.5), plus `shape(i)`.
template <class F>
std::vector<double> series(int n, double rho, unsigned seed, F shape) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> normal;
  std::vector<double> v(n);
  double x = normal(g);
  for (int i = 0; i < n; ++i) {
    v[i] = x + shape(i);
    x = rho * x + std::sqrt(1 - rho * rho) * normal(g);
  }
  return v;
}

SteadyVerdict judge(const std::vector<double>& v) {
  const std::vector<double> w(v.size(), 1.0);
  return judgeSteady(v, w, blockAverage(v, w));
}

/// The quick-start input at N = 120, a row every 0.01 and a checkpoint every 0.1 of strain, not
/// going on until steady (unless `more` sets run.strain_max).
std::string smallRun(const std::string& more) {
  return std::string(SHEARJAM_SOURCE_DIR) +
         "/inputs/quickstart.toml --set system.N=120 --set run.output_strain=0.01 "
         "--set run.checkpoint_strain=0.1 --set run.strain_max=0 " +
         more;
}

/// A summary.json without its wall-clock line: what must match between a run and its restart.
std::string withoutWallTime(std::string summary) {
  const auto at = summary.find("\"wall_seconds\"");
  return summary.erase(at, summary.find('\n', at) - at);
}

}  // namespace

TEST(SteadyState, StationaryNoiseIsSteady) {
  // 100 rows, as 5 strain units at output_strain 0.05. At 3 combined errors a stationary window
  // is called a drift with a chance of ~0.3% (more where blocking underestimates the halves'
  // errors); of these 40 seeds none is.
  int steady = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const SteadyVerdict s = judge(series(100, 0.5, seed, [](int) { return 10.0; }));
    EXPECT_LT(s.drift, kDriftSigmas) << "seed " << seed << ": " << s.reason;
    steady += s.steady;
  }
  EXPECT_EQ(steady, 40);
}

TEST(SteadyState, AStepInTheWindowIsADrift) {
  // The mean jumps by 4 noise amplitudes (a network percolating after the transient was cut) at
  // a quarter, a third or half of the window. (A step within the first tenth moves the mean by a
  // tenth of its size, about one error here, and is not flagged: "auto" transients cut it.)
  for (int at : {25, 33, 50})
    for (unsigned seed = 1; seed <= 20; ++seed) {
      const SteadyVerdict s =
          judge(series(100, 0.5, seed, [at](int i) { return i < at ? 5.0 : 9.0; }));
      EXPECT_FALSE(s.steady) << "step at " << at << ", seed " << seed;
      EXPECT_GT(s.drift, kDriftSigmas) << "step at " << at << ", seed " << seed;
      EXPECT_NE(s.reason.find("drift"), std::string::npos);
    }
}

TEST(SteadyState, ALinearDriftIsFlagged) {
  // Four noise amplitudes of drift across the window: the halves differ by two (~6 errors).
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const SteadyVerdict s = judge(series(100, 0.5, seed, [](int i) { return 0.04 * i; }));
    EXPECT_FALSE(s.steady) << "seed " << seed << ": " << s.reason;
  }
}

TEST(SteadyState, TooFewSamplesAreNotJudgedSteady) {
  const SteadyVerdict s = judge(series(kMinSteadySamples - 1, 0.0, 3, [](int) { return 1.0; }));
  EXPECT_FALSE(s.steady);
  EXPECT_NE(s.reason.find("too few"), std::string::npos);
}

TEST(SteadyState, StatisticalInefficiencyOfAr1) {
  // g = (1 + ρ)/(1 − ρ) for AR(1): 19 at ρ = 0.9; 1 for white noise.
  const std::vector<double> ar = series(1 << 15, 0.9, 7, [](int) { return 0.0; });
  EXPECT_NEAR(statisticalInefficiency(ar), 19.0, 0.15 * 19);
  const std::vector<double> white = series(1 << 15, 0.0, 8, [](int) { return 0.0; });
  EXPECT_NEAR(statisticalInefficiency(white), 1.0, 0.1);
}

TEST(SteadyState, EquilibrationStartFindsTheEndOfARelaxation) {
  // A start-up that relaxes from +8 with a decay of 8 rows: it is below the noise by row ~20.
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const std::vector<double> v =
        series(200, 0.5, seed, [](int i) { return 8.0 * std::exp(-i / 8.0); });
    const int t0 = equilibrationStart(v);
    EXPECT_GE(t0, 5) << "seed " << seed;
    EXPECT_LE(t0, 100) << "seed " << seed;
    // What is left after t0 passes the drift test, and its mean is the stationary one (0).
    const std::vector<double> tail(v.begin() + t0, v.end());
    const std::vector<double> w(tail.size(), 1.0);
    const MeanError m = blockAverage(tail, w);
    EXPECT_LT(judge(tail).drift, kDriftSigmas) << "seed " << seed;
    EXPECT_LT(std::fabs(m.mean), 3 * m.error) << "seed " << seed << ", t0 " << t0;
  }
  // A stationary series needs no transient cut beyond a few rows.
  EXPECT_LE(equilibrationStart(series(200, 0.5, 99, [](int) { return 0.0; })), 20);
}

TEST(SteadyState, AutoTransientRunIsJudgedAndRestartsBitIdentically) {
  // run.transient_strain = "auto" keeps every row until the end: a run extended from its
  // checkpoint must pick the same transient and write the same summary as the straight run.
  namespace fs = std::filesystem;
  const fs::path dir = test::scratchDir("steady_auto");
  const std::string input = smallRun("--set run.transient_strain=auto");
  const std::string straight = (dir / "straight").string(), parts = (dir / "parts").string();
  ASSERT_EQ(test::shell("run " + input + " --set run.strain=0.2 --out " + straight).status, 0);
  ASSERT_EQ(test::shell("run " + input + " --set run.strain=0.1 --out " + parts).status, 0);
  const test::Outcome r = test::shell("run " + input + " --set run.strain=0.2 --restart " + parts);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string a = test::slurp(fs::path(straight) / "summary.json");
  EXPECT_EQ(withoutWallTime(a), withoutWallTime(test::slurp(fs::path(parts) / "summary.json")));
  EXPECT_EQ(test::slurp(fs::path(straight) / "correlation.csv"),
            test::slurp(fs::path(parts) / "correlation.csv"));
  EXPECT_NE(a.find("\"transient_auto\": true"), std::string::npos) << a;
  EXPECT_NE(a.find("\"steady_reason\": \""), std::string::npos) << a;
  EXPECT_NE(r.output.find("after a transient of strain"), std::string::npos) << r.output;
}

TEST(SteadyState, RunNotSteadyGoesOnToStrainMaxAndAnExtensionIsBitIdentical) {
  // Strain 0.15 with 0.05 of transient leaves 10 rows, fewer than the 16 a steady window needs:
  // with run.strain_max the run goes on, judged again every checkpoint_strain (0.1). A run that
  // ended unsteady and is restarted with run.strain_max must stop where the straight run did.
  namespace fs = std::filesystem;
  const fs::path dir = test::scratchDir("steady_extend");
  const std::string input = smallRun("--set run.transient_strain=0.05 --set run.strain=0.15");
  const std::string straight = (dir / "straight").string(), parts = (dir / "parts").string();
  const test::Outcome s =
      test::shell("run " + input + " --set run.strain_max=0.45 --out " + straight);
  ASSERT_EQ(s.status, 0) << s.output;
  EXPECT_NE(s.output.find("not steady at strain 0.15"), std::string::npos) << s.output;
  EXPECT_NE(s.output.find("going on to 0.2500"), std::string::npos) << s.output;
  ASSERT_EQ(test::shell("run " + input + " --out " + parts).status, 0);
  const std::string first = test::slurp(fs::path(parts) / "summary.json");
  EXPECT_NE(first.find("\"steady\": false"), std::string::npos) << first;
  const test::Outcome r =
      test::shell("run " + input + " --set run.strain_max=0.45 --restart " + parts);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string a = test::slurp(fs::path(straight) / "summary.json");
  EXPECT_EQ(withoutWallTime(a), withoutWallTime(test::slurp(fs::path(parts) / "summary.json")));
  EXPECT_EQ(test::slurp(fs::path(straight) / "series.csv"),
            test::slurp(fs::path(parts) / "series.csv"));
  // It stopped at its first step past a point of the check grid (0.25, 0.35 or 0.45): steady
  // there, or at run.strain_max. Its last row is that step; the one before is short of it.
  const std::vector<double> strains = test::seriesStrains(fs::path(straight) / "series.csv");
  ASSERT_GE(strains.size(), 2u);
  const double end = strains.back(), grid = 0.15 + 0.1 * std::floor((end - 0.15) / 0.1 + 1e-9);
  EXPECT_GE(grid, 0.25 - 1e-9) << end;
  EXPECT_LT(strains[strains.size() - 2], grid) << end;
  EXPECT_NEAR(std::stod(a.substr(a.find("\"strain\": ") + 10)), end, 1e-6);
  const bool steady = a.find("\"steady\": true") != std::string::npos;
  EXPECT_TRUE(steady || grid > 0.449) << a;
}

TEST(SteadyState, EveryErrorSaysWhetherItsBlockingReachedAPlateau) {
  // Each observable's error and its plateau flag, recomputed from the series' rows after the
  // transient (weighted by their time) with the same blocking, must be what the summary says.
  // This frictional rate-controlled run (100 rows) gives some flags true, some false.
  namespace fs = std::filesystem;
  const fs::path dir = test::scratchDir("steady_flags");
  const fs::path input = dir / "in.toml";
  std::ofstream(input) << "[system]\nN = 100\nphi = 0.45\n[physics]\nmu_s = 1\n[shear]\n"
                          "control = \"rate\"\n[run]\nstrain = 1.2\ntransient_strain = 0.2\n"
                          "output_strain = 0.01\n";
  const std::string out = (dir / "run").string();
  ASSERT_EQ(test::shell("run " + input.string() + " --out " + out).status, 0);
  const std::string summary = test::slurp(fs::path(out) / "summary.json");
  const std::vector<std::vector<double>> table = test::seriesRows(fs::path(out) / "series.csv");
  const struct {
    const char* name;
    int column;
  } observables[] = {{"eta_r", 3},    {"N1", 4}, {"N2", 5},
                     {"pressure", 6}, {"Z", 7},  {"frictional_fraction", 9}};
  for (const auto& o : observables) {
    std::vector<double> values, weights;
    for (std::size_t i = 1; i < table.size(); ++i)
      if (table[i][0] > 0.2)
        values.push_back(table[i][o.column]), weights.push_back(table[i][1] - table[i - 1][1]);
    ASSERT_GE(values.size(), 16u);
    const MeanError m = blockAverage(values, weights);
    const std::string key = std::string("\"") + o.name + "_err_converged\": ";
    const auto at = summary.find(key);
    ASSERT_NE(at, std::string::npos) << o.name;
    EXPECT_EQ(summary.compare(at + key.size(), 4, "true") == 0, m.plateau) << o.name;
    const std::string err = std::string("\"") + o.name + "_err\": ";
    const double reported = std::stod(summary.substr(summary.find(err) + err.size()));
    EXPECT_NEAR(reported, m.error, 1e-4 * std::fabs(m.error) + 1e-12) << o.name;
  }
}
