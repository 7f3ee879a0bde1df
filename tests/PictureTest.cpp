// SPDX-License-Identifier: BSD-3-Clause
// `shearjam run` draws run.png after every run (analysis/plot_run.py) and prints its result
// once; without Python or matplotlib the run still finishes and one line says why no picture.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "Shell.hpp"

namespace fs = std::filesystem;
using shearjam::test::shell;
using shearjam::test::slurp;

namespace {

/// The quick-start input, tiny: a run of a few seconds whose summary and series are complete.
const std::string kRun = std::string(SHEARJAM_SOURCE_DIR) +
                         "/inputs/quickstart.toml --set system.N=60 --set run.strain=0.04"
                         " --set run.transient_strain=0.01 --set run.output_strain=0.005"
                         " --set run.checkpoint_strain=0.04 --set run.strain_max=0";

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

/// The lines of TEXT that start with PREFIX.
int linesStartingWith(const std::string& text, const std::string& prefix) {
  return count("\n" + text, "\n" + prefix);
}

}  // namespace

TEST(Picture, EveryRunDrawsRunPngAndPrintsItsResultOnce) {
  const fs::path dir = shearjam::test::scratchDir("picture_run");
  const shearjam::test::Outcome r = shell("run " + kRun + " --out " + (dir / "run").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::file_size(dir / "run" / "run.png") > 0);
  EXPECT_EQ(linesStartingWith(r.output, "picture: "), 1) << r.output;
  EXPECT_EQ(linesStartingWith(r.output, "output: "), 1) << r.output;
  EXPECT_EQ(linesStartingWith(r.output, "eta_r = "), 1) << r.output;
  // The picture says what the run was: its verdict and its parameters (the script's sidecar).
  const std::string summary = slurp(dir / "run" / "summary.json");
  const std::string drawn = slurp(dir / "run" / "run.png.json");
  const bool steady = summary.find("\"steady\": true") != std::string::npos;
  EXPECT_NE(drawn.find(steady ? "\"steady: eta_r = " : "\"NOT STEADY: eta_r = "), std::string::npos)
      << drawn;
  for (const char* p : {"N = 60", "phi = 0.45", "{mu_s, mu_r} = {1, 0.5}", "sigma/sigma0 = 10"})
    EXPECT_NE(drawn.find(p), std::string::npos) << p << "\n" << drawn;
}

TEST(Picture, WithoutMatplotlibOrPythonTheRunFinishesAndSaysWhyNoPicture) {
  const fs::path dir = shearjam::test::scratchDir("picture_none");
  // Debian's python3 without its site packages: a real interpreter that has no matplotlib.
  const fs::path bare = dir / "python-without-site";
  std::ofstream(bare) << "#!/bin/sh\nexec /usr/bin/python3 -S \"$@\"\n";
  fs::permissions(bare, fs::perms::owner_all);
  struct Case {
    std::string python, says;
  };
  const Case cases[] = {{bare.string(), "cannot import matplotlib"},
                        {(dir / "no-such-python").string(), "no python at"}};
  for (const Case& c : cases) {
    const fs::path out = dir / ("run-" + fs::path(c.python).filename().string());
    const shearjam::test::Outcome r =
        shearjam::test::sh("SHEARJAM_PYTHON=" + c.python + " " + SHEARJAM_BINARY + " run " + kRun +
                           " --out " + out.string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::exists(out / "summary.json")) << c.python;
    EXPECT_FALSE(fs::exists(out / "run.png")) << c.python;
    EXPECT_EQ(linesStartingWith(r.output, "no run.png: "), 1) << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << r.output;
    EXPECT_EQ(count(r.output, "Traceback"), 0) << r.output;
    EXPECT_EQ(linesStartingWith(r.output, "output: "), 1) << r.output;
  }
}
