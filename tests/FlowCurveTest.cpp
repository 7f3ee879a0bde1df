// SPDX-License-Identifier: BSD-3-Clause
// The flow-curve command: one run per stress, the table, the plot, and resuming.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "Shell.hpp"
#include "run/FlowCurve.hpp"

using namespace shearjam;
namespace fs = std::filesystem;
using test::slurp;

TEST(FlowCurve, OneRunPerStressOneTableOnePlotAndFinishedPointsAreKept) {
  const fs::path dir = test::scratchDir("flowcurve");
  fs::create_directories(dir);
  const fs::path input = dir / "fc.toml";
  std::ofstream(input) << "[system]\nN = 60\nphi = 0.3\n[physics]\nmu_s = 1.0\nmu_r = 0.5\n"
                          "[shear]\ncontrol = \"stress\"\n[run]\nstrain = 0.02\n"
                          "transient_strain = 0.01\noutput_strain = 0.005\n"
                          "[units]\nforce_nN = 1.0\nradius_um = 1.0\nviscosity_Pas = 0.001\n";
  const fs::path out = dir / "out";
  const std::string args = "flowcurve " + input.string() + " --stress 1 5 --out " + out.string();
  test::Outcome r = test::shell(args);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string table = slurp(out / "flowcurve.csv");
  std::istringstream rows(table);
  std::string header, row1, row2, extra;
  std::getline(rows, header), std::getline(rows, row1), std::getline(rows, row2);
  EXPECT_FALSE(std::getline(rows, extra));
  EXPECT_EQ(header.rfind("sigma,eta_r,eta_r_err,N1_over_sigma,", 0), 0u) << header;
  EXPECT_NE(header.find("sigma_Pa"), std::string::npos);
  EXPECT_EQ(row1.rfind("1,", 0), 0u) << row1;
  EXPECT_EQ(row2.rfind("5,", 0), 0u) << row2;
  // σ0 = F0/(6π a²) = 1 nN/(6π µm²) = 53.05 Pa: σ = 5 σ0 is 265.3 Pa.
  EXPECT_NE(row2.find(",265.258,"), std::string::npos) << row2;
  for (const char* p : {"stress=1/summary.json", "stress=5/series.csv", "flowcurve.png"})
    EXPECT_TRUE(fs::exists(out / p)) << p;
  // The picture's title carries the curve's parameters (from the plot script's sidecar), and
  // its legend no directory name (one curve: nothing differs between curves).
  const std::string drawn = slurp(out / "flowcurve.png.json");
  for (const char* p : {"phi = 0.3", "{mu_s, mu_r} = {1, 0.5}", "N = 60", "lambda = ", "repulsion ",
                        "strain averaged "})
    EXPECT_NE(drawn.find(p), std::string::npos) << p << "\n" << drawn;
  EXPECT_EQ(drawn.find("\"out\""), std::string::npos) << drawn;
  // The table is the summaries: read back, the same.
  const RunSummary s = readSummary((out / "stress=5" / "summary.json").string());
  EXPECT_GT(s.eta_r, 1);
  EXPECT_GT(s.shearRate, 0);
  // Again: nothing reruns, the table is rebuilt identically.
  r = test::shell(args);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("finished, kept"), std::string::npos) << r.output;
  EXPECT_EQ(slurp(out / "flowcurve.csv"), table);
}

TEST(FlowCurve, RefusesARateControlledInput) {
  const auto dir = test::scratchDir("flowcurve_rate");
  const fs::path input = dir / "rate.toml";
  std::ofstream(input) << "[shear]\ncontrol = \"rate\"\n";
  const test::Outcome r =
      test::shell("flowcurve " + input.string() + " --stress 1 --out " + (dir / "out").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("shear.control = \"stress\""), std::string::npos) << r.output;
}

TEST(FlowCurve, ResumesAnInterruptedPointFromItsCheckpoint) {
  // A point with a checkpoint but no summary (as left by a kill) continues where it stopped:
  // its series ends up as long as a straight run's. Euler's short steps: each interrupted run
  // ends, with a row, at the output strain it passes first.
  const auto dir = test::scratchDir("flowcurve_resume");
  const fs::path input = dir / "fc.toml";
  std::ofstream(input) << "[system]\nN = 60\nphi = 0.3\n[shear]\ncontrol = \"stress\"\n"
                          "[integrator]\nmethod = \"euler\"\n"
                          "[run]\nstrain = 0.02\ntransient_strain = 0.005\noutput_strain = 0.005\n";
  const fs::path out = dir / "out", point = out / "stress=2";
  ASSERT_EQ(test::shell("run " + input.string() + " --set shear.stress=2 --set run.strain=0.01 " +
                        "--out " + point.string())
                .status,
            0);
  fs::remove(point / "summary.json");
  const test::Outcome r =
      test::shell("flowcurve " + input.string() + " --stress 2 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("resuming"), std::string::npos) << r.output;
  std::istringstream series(slurp(point / "series.csv"));
  int rows = -1;  // the header
  for (std::string line; std::getline(series, line);) ++rows;
  EXPECT_EQ(rows, 4) << "0.02 of strain in rows of 0.005, none doubled";
  EXPECT_TRUE(fs::exists(point / "summary.json"));
}
