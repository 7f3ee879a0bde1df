// SPDX-License-Identifier: BSD-3-Clause
// Sweeps: reading sweep files, one directory per point, the same sweep.csv with and without MPI,
// and an interrupted sweep that resumes only what is missing.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "Shell.hpp"
#include "config/Params.hpp"
#include "config/Sweep.hpp"

using namespace shearjam;
namespace fs = std::filesystem;
using test::slurp;

namespace {

/// A base input and a 4-point sweep over it (each point about half a second on one thread).
fs::path writeSweep(const fs::path& dir, double strain = 0.04) {
  std::ofstream(dir / "base.toml") << "[system]\nN = 80\nphi = 0.4\n[shear]\ncontrol = "
                                      "\"stress\"\n[run]\nstrain = "
                                   << strain
                                   << "\ntransient_strain = "
                                      "0.01\noutput_strain = 0.01\n";
  std::ofstream(dir / "sweep.toml") << "base = \"base.toml\"\n[set]\n\"physics.mu_r\" = 0.5\n"
                                       "[vary]\n\"shear.stress\" = [1.0, 10.0]\n"
                                       "\"physics.mu_s\" = [1.0, \"inf\"]\n";
  return dir / "sweep.toml";
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// One thread per process: serial and MPI runs must do identical arithmetic.
const std::string kOneThread = "OMP_NUM_THREADS=1 ";

}  // namespace

TEST(Sweep, ReadsTheProductExplicitPointsAndNamesThem) {
  const fs::path dir = test::scratchDir("sweep_read");
  std::ofstream(dir / "base.toml") << "[system]\nN = 50\n";
  std::ofstream(dir / "s.toml") << "base = \"base.toml\"\n[set]\n\"system.phi\" = 0.3\n"
                                   "[vary]\n\"shear.stress\" = [1, 10, 100]\n"
                                   "\"physics.mu_r\" = [0.0, 0.5]\n"
                                   "[[point]]\n\"physics.mu_s\" = \"inf\"\n"
                                   "[[point]]\n\"physics.mu_s\" = 1.0\n";
  const SweepPlan plan = readSweep((dir / "s.toml").string());
  EXPECT_EQ(plan.base, (dir / "base.toml").lexically_normal().string());
  EXPECT_EQ(plan.set, std::vector<std::string>{"system.phi=0.3"});
  ASSERT_EQ(plan.points.size(), 12u) << "two explicit points × the 3 × 2 product";
  EXPECT_EQ(plan.keys, (std::vector<std::string>{"physics.mu_s", "physics.mu_r", "shear.stress"}));
  EXPECT_EQ(plan.points[0].name(), "physics.mu_s=inf,physics.mu_r=0,shear.stress=1");
  EXPECT_EQ(plan.points[1].name(), "physics.mu_s=inf,physics.mu_r=0,shear.stress=10")
      << "last key fastest";
  EXPECT_EQ(plan.points[3].name(), "physics.mu_s=inf,physics.mu_r=0.5,shear.stress=1");
  EXPECT_EQ(plan.points[6].name(), "physics.mu_s=1,physics.mu_r=0,shear.stress=1");
  const Params p = loadParams(plan.base, plan.points[0].overrides());
  EXPECT_TRUE(std::isinf(p.physics.mu_s));
  EXPECT_EQ(p.shear.stress, 1.0);
  // Explicit points alone: just those.
  std::ofstream(dir / "t.toml") << "base = \"base.toml\"\n[[point]]\n\"system.phi\" = 0.3\n"
                                   "[[point]]\n\"system.phi\" = 0.35\n";
  EXPECT_EQ(readSweep((dir / "t.toml").string()).points.size(), 2u);
}

TEST(Sweep, RefusesBadKeysAndValuesNamingThePoint) {
  const fs::path dir = test::scratchDir("sweep_bad");
  std::ofstream(dir / "base.toml") << "[system]\nN = 50\n";
  std::ofstream(dir / "a.toml") << "base = \"base.toml\"\n[vary]\n\"physics.mu_q\" = [1]\n";
  std::ofstream(dir / "b.toml") << "base = \"base.toml\"\n[vary]\n\"system.phi\" = [0.3, 0.9]\n";
  std::ofstream(dir / "c.toml") << "[vary]\n\"system.phi\" = [0.3]\n";
  // (A named vector: nvcc 11.8 cannot deduce a braced list in a range-for.)
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"a.toml", "physics.mu_q"}, {"b.toml", "system.phi=0.9"}, {"c.toml", "base"}};
  for (const auto& [file, words] : cases) {
    try {
      readSweep((dir / file).string());
      ADD_FAILURE() << file << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  }
}

TEST(Sweep, MpiAndSerialSweepsWriteTheSameTable) {
  if (test::sh("command -v mpirun").status != 0) GTEST_SKIP() << "no mpirun";
  const fs::path dir = test::scratchDir("sweep_mpi");
  const fs::path sweep = writeSweep(dir);
  const test::Outcome serial = test::sh(kOneThread + SHEARJAM_BINARY + " sweep " + sweep.string() +
                                        " --out " + (dir / "serial").string());
  ASSERT_EQ(serial.status, 0) << serial.output;
  const test::Outcome mpi =
      test::sh(kOneThread +
               "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -np 2 "
               "--oversubscribe " +
               SHEARJAM_BINARY + " sweep " + sweep.string() + " --out " + (dir / "mpi").string());
  ASSERT_EQ(mpi.status, 0) << mpi.output;
  const std::string table = slurp(dir / "serial" / "sweep.csv");
  EXPECT_EQ(table, slurp(dir / "mpi" / "sweep.csv"));
  EXPECT_EQ(count(table, "\n"), 5) << table;
  EXPECT_EQ(count(table, ",finished,"), 4) << table;
  EXPECT_NE(table.find("\"physics.mu_s=inf,shear.stress=10\",inf,10,finished,"), std::string::npos)
      << table;
  for (const char* point : {"physics.mu_s=1,shear.stress=1", "physics.mu_s=inf,shear.stress=10"})
    EXPECT_TRUE(fs::exists(dir / "mpi" / point / "summary.json")) << point;
}

TEST(Sweep, AKilledSweepResumesOnlyWhatIsMissing) {
  const fs::path dir = test::scratchDir("sweep_resume");
  // Points long enough (~0.25 s each here) that the kill below lands inside the second one.
  const fs::path sweep = writeSweep(dir, 0.12);
  const std::string run = kOneThread + SHEARJAM_BINARY + " sweep " + sweep.string() + " --out ";
  ASSERT_EQ(test::sh(run + (dir / "straight").string()).status, 0);
  // Kill (SIGTERM) while the second point runs: at its first progress line (the third of the
  // sweep: each point prints one at its first output, 0.01 of its 0.12 strain, and one at its
  // end), with its handler in place and most of its steps ahead. A fixed delay after the first
  // point's end could land in the second's start-up or after its end.
  const fs::path killed = dir / "killed";
  const std::string log = (dir / "killed.log").string();
  const test::Outcome k = test::sh(fmt::format(
      "{}{} >{} 2>&1 & pid=$!; "
      "until [ $(grep -c '^strain ' {}) -ge 3 ] || ! kill -0 $pid 2>/dev/null; do sleep 0.002; "
      "done; kill -TERM $pid; wait $pid; echo \"rc=$?\"; cat {}",
      run, killed.string(), log, log, log));
  ASSERT_NE(k.output.find("rc=143"), std::string::npos) << k.output;
  EXPECT_FALSE(fs::exists(killed / "sweep.csv")) << "the table is written at the end";
  const test::Outcome again = test::sh(run + killed.string());
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(count(again.output, "finished, kept"), 1) << again.output;
  EXPECT_EQ(count(again.output, "resuming"), 1) << again.output;
  EXPECT_EQ(slurp(dir / "straight" / "sweep.csv"), slurp(killed / "sweep.csv"))
      << "restarts are bit-identical, so the tables are too";
  // Once more: nothing left to run.
  const test::Outcome done = test::sh(run + killed.string());
  EXPECT_EQ(count(done.output, "finished, kept"), 4) << done.output;
}

TEST(Sweep, RunStrainMaxGoesOnWithFinishedPointsThatAreNotSteady) {
  // 0.04 strain at 0.01 per row: 3 rows after the transient, never steady (16 needed). Added
  // to the sweep, run.strain_max takes each finished point on from its checkpoint, once.
  const fs::path dir = test::scratchDir("sweep_extend");
  const fs::path sweep = writeSweep(dir);
  const std::string run = kOneThread + SHEARJAM_BINARY + " sweep ";
  const std::string out = (dir / "out").string();
  ASSERT_EQ(test::sh(run + sweep.string() + " --out " + out).status, 0);
  std::string text = slurp(sweep);
  const std::string set = "[set]\n";
  text.insert(text.find(set) + set.size(), "\"run.strain_max\" = 0.07\n");
  std::ofstream(dir / "longer.toml") << text;
  const test::Outcome longer = test::sh(run + (dir / "longer.toml").string() + " --out " + out);
  ASSERT_EQ(longer.status, 0) << longer.output;
  EXPECT_EQ(count(longer.output, "not steady, going on towards run.strain_max = 0.07"), 4)
      << longer.output;
  for (const auto& point : fs::directory_iterator(out)) {
    if (!point.is_directory()) continue;
    // It stopped at its first step past strain_max: its last row is there, the one before is
    // short of it.
    const std::vector<double> strains = test::seriesStrains(point.path() / "series.csv");
    ASSERT_GE(strains.size(), 2u) << point.path();
    EXPECT_GE(strains.back(), 0.07) << point.path();
    EXPECT_LT(strains[strains.size() - 2], 0.07) << point.path();
    EXPECT_NE(slurp(point.path() / "input.toml").find("strain_max = 0.07"), std::string::npos);
  }
  const test::Outcome again = test::sh(run + (dir / "longer.toml").string() + " --out " + out);
  EXPECT_EQ(count(again.output, "finished, kept"), 4) << again.output;
}
