// SPDX-License-Identifier: BSD-3-Clause
// Checkpoints and restarts: the state round trip, bit-identical continuation (in process and
// through the command line, after a SIGTERM or SIGKILL at a random moment), atomic writes,
// checksums that refuse damaged data, and the output-directory protection.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sched.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>

#include "Shell.hpp"
#include "TestSystems.hpp"
#include "io/Checkpoint.hpp"
#include "io/Hdf5.hpp"
#include "run/Restart.hpp"
#include "run/Run.hpp"
#include "sim/Simulation.hpp"

using namespace shearjam;
namespace fs = std::filesystem;
using test::shell;
using test::slurp;

namespace {

Params frictionalParams(const std::string& control) {
  Params p;
  p.system.N = 100;
  p.system.phi = 0.45;
  p.shear.control = *choice::parse<choice::Control>(control);
  p.shear.stress = 10;
  p.shear.rate = 10;
  p.physics.mu_s = 1;
  p.physics.mu_r = 0.5;
  test::displacementSteps(p, choice::Method::Midpoint);
  p.run.output_strain = 0.01;  // k_n "auto" adapts every 0.001 of strain: it must carry over
  return p;
}

void expectSameState(const SimulationState& a, const SimulationState& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.strain, b.strain);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.rate, b.rate);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.nextStep, b.nextStep);
  EXPECT_EQ(a.lastStepSlip, b.lastStepSlip);
  EXPECT_EQ(a.rejectedSteps, b.rejectedSteps);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.redoCauses, b.redoCauses);
  EXPECT_EQ(a.spectralRadius, b.spectralRadius);
  EXPECT_EQ(a.kn, b.kn);
  EXPECT_EQ(a.box.offset, b.box.offset);
  EXPECT_EQ(a.neighbors, b.neighbors);
  EXPECT_EQ(a.xi, b.xi);
  EXPECT_EQ(a.psi, b.psi);
  EXPECT_EQ(a.flags, b.flags);
  EXPECT_EQ(a.W, b.W);
  EXPECT_EQ(a.parts, b.parts);
  EXPECT_EQ(a.solveHistory, b.solveHistory);
  EXPECT_EQ(a.solveTimes, b.solveTimes);
  EXPECT_EQ(a.previousSolution, b.previousSolution);
  EXPECT_EQ(a.pivotInverse, b.pivotInverse);
  EXPECT_EQ(a.pivots, b.pivots);
  EXPECT_EQ(a.pivotLayout, b.pivotLayout);
}

/// Summary text without the wall-clock field.
std::string withoutWallTime(std::string s) {
  const auto at = s.find("\"wall_seconds\"");
  return at == std::string::npos ? s : s.erase(at, s.find('\n', at) - at);
}

/// A run that was interrupted and restarted against the same run done straight: the same table,
/// summary, final state and trajectory frames (none lost or doubled). A trajectory a kill left
/// damaged was set aside (trajectory.damaged.h5, said on stderr): the new one holds the straight
/// run's last frames, from the checkpoint on.
void expectSameRun(const std::string& straight, const std::string& killed,
                   const std::string& context) {
  const bool setAside = fs::exists(fs::path(killed) / "trajectory.damaged.h5");
  EXPECT_EQ(slurp(fs::path(straight) / "series.csv"), slurp(fs::path(killed) / "series.csv"))
      << context;
  EXPECT_EQ(withoutWallTime(slurp(fs::path(straight) / "summary.json")),
            withoutWallTime(slurp(fs::path(killed) / "summary.json")))
      << context;
  const Checkpoint a = readCheckpoint((fs::path(straight) / "checkpoint.h5").string());
  const Checkpoint b = readCheckpoint((fs::path(killed) / "checkpoint.h5").string());
  expectSameState(a.sim, b.sim);
  h5::Handle fa = h5::openFile((fs::path(straight) / "trajectory.h5").string(), h5::Mode::Read);
  h5::Handle fb = h5::openFile((fs::path(killed) / "trajectory.h5").string(), h5::Mode::Read);
  for (const char* set : {"particles/all/position/value", "particles/all/position/step",
                          "observables/contacts/normal_force/value", "observables/eta_r/value"}) {
    std::vector<hsize_t> da, db;
    const auto va = h5::readArray<double>(fa, set, &da), vb = h5::readArray<double>(fb, set, &db);
    EXPECT_EQ(da[0], 4u) << set << ": one frame per 0.05 of strain" << context;
    ASSERT_GE(da[0], db[0]) << set << context;
    if (setAside) {
      EXPECT_GE(db[0], 1u) << set << ": the frames from the checkpoint on" << context;
    } else {
      EXPECT_EQ(da, db) << set << context;
    }
    // The straight run's last frames (all of them unless set aside). The contacts' extent is
    // the largest count of the file's frames: a new file's may be smaller.
    if (setAside && std::string(set).find("contacts") != std::string::npos) continue;
    ASSERT_EQ(va.size() / da[0] * db[0], vb.size()) << set << context;
    const size_t skip = va.size() - vb.size();
    for (size_t q = 0; q < vb.size(); ++q)
      ASSERT_TRUE(va[skip + q] == vb[q] || (std::isnan(va[skip + q]) && std::isnan(vb[q])))
          << set << " " << q << context;
  }
}

const std::string kInput = std::string(SHEARJAM_SOURCE_DIR) + "/inputs/quickstart.toml";
const std::string kSmall =
    " --set system.N=120 --set run.output_strain=0.05 --set run.checkpoint_strain=0.1"
    " --set run.transient_strain=0.05 --set run.strain_max=0";  // no going on until steady

}  // namespace

TEST(Checkpoint, RestartContinuesBitIdentically) {
  // 2n steps straight vs n steps, checkpoint file, new Simulation, n steps: every array equal.
  // Holds for any thread count as long as it is the same (our reductions are deterministic).
  // "stress/team": every thread on each column over pipelined domains (the kept factorization
  // belongs to that order). "rate/error", "stress/error": integrator.step = "error", whose
  // proposed next step must carry over (a tolerance that rejects steps, to carry those too);
  // "/rkc": the same with integrator.method = "rkc" (4 stages); "/rkcauto": stages "auto",
  // whose spectral radius estimate must carry over (re-estimated at step 25, after the restart);
  // "/onset": "rkcauto" with today's spring_onset "bounded" (the others run "free");
  // "/heunlast": heun with slip_source "last_step", whose last step's slip must carry over.
  const fs::path dir = test::scratchDir("checkpoint_restart");
  for (const std::string variant :
       {"stress", "rate", "stress/team", "rate/error", "stress/error", "rate/rkc", "stress/rkc",
        "rate/rkcauto", "stress/rkcauto", "stress/onset", "stress/heunlast"}) {
    const std::string control = variant.substr(0, variant.find('/'));
    const std::string how =
        variant.find('/') == std::string::npos ? "" : variant.substr(variant.find('/') + 1);
    Params p = frictionalParams(control);
    if (how == "team") p.solver.columns = choice::Columns::Team;
    const bool rkc = how == "rkc" || how == "rkcauto" || how == "onset";
    if (how == "error" || rkc) {
      p.integrator.step = choice::StepRule::Error;
      p.integrator.tolerance = 1e-5;
      p.integrator.disp_max = 0.05;
      // "/error": the midpoint with "smooth", whose short steps still end while k_n adapts;
      // "/rkc*" carry the default "cones". Onset steps "free": "bounded" leaves nothing to
      // redo in 20 steps, and the redos' bookkeeping is what must survive the restart.
      if (how == "error") p.integrator.error_model = choice::ErrorModel::Smooth;
      if (how != "onset") p.integrator.spring_onset = choice::SpringOnset::Free;
    }
    if (rkc) p.integrator.method = choice::Method::Rkc, p.integrator.stages = how == "rkc" ? 4 : 0;
    if (how == "heunlast")  // LF_DEM's step: the slip bound from the last step's velocities
      p.integrator.method = choice::Method::Heun,
      p.integrator.slip_source = choice::SlipSource::LastStep;
    // rkc's steps are longer: fewer of them end while k_n "auto" still adapts.
    const int n = rkc ? 20 : 60;
    Simulation straight(p, generatePacking(p.system));
    Simulation first(p, generatePacking(p.system));
    for (int k = 0; k < n; ++k) straight.step(), first.step();
    Checkpoint c;
    c.input = toToml(p);
    c.sim = first.state();
    std::string name = variant;
    std::replace(name.begin(), name.end(), '/', '_');
    const std::string path = (dir / (name + ".h5")).string();
    writeCheckpoint(path, c);
    const Checkpoint back = readCheckpoint(path);
    expectSameState(c.sim, back.sim);
    Simulation second(p, configurationOf(back.sim));
    second.restore(back.sim);
    for (int k = 0; k < n; ++k) {
      const StepInfo a = straight.step(), b = second.step();
      ASSERT_EQ(a.dt, b.dt) << variant << " step " << k;
      ASSERT_EQ(a.stress.part[kContact].xy, b.stress.part[kContact].xy) << variant << " step " << k;
    }
    const SimulationState a = straight.state(), b = second.state();
    expectSameState(a, b);
    int springs = 0;
    for (double v : a.xi) springs += v != 0;
    EXPECT_GT(springs, 10) << variant << ": the test must carry stretched springs";
    EXPECT_NE(c.sim.kn, a.kn) << variant << ": k_n adapted in the second half";
    EXPECT_EQ(c.sim.solveHistory, 2) << variant << ": the warm-start history is carried";
    if (how == "heunlast") {
      EXPECT_GT(c.sim.lastStepSlip, 0) << variant << ": the last step's slip is carried";
    }
    if (how == "rkcauto" || how == "onset") {
      EXPECT_GT(c.sim.spectralRadius, 0) << variant << ": the estimate is carried";
    }
    if (how == "error" || rkc) {
      EXPECT_GT(c.sim.nextStep, 0) << variant << ": the controller's proposal is carried";
      if (how != "onset") {
        EXPECT_GT(a.rejectedSteps, 0) << variant << ": the test must redo steps";
      }
    }
    EXPECT_EQ(c.sim.pivotLayout,
              how == "team" && Kokkos::DefaultHostExecutionSpace().concurrency() > 1
                  ? -Kokkos::DefaultHostExecutionSpace().concurrency()
                  : 1)
        << variant << ": the factorization's order";
  }
}

// A checkpoint taken right before a step that rebuilds the neighbor list: that step's new sweep
// order must refactor, as the straight run does, not keep the checkpoint's factorization (which
// belongs to the old order's positions: M stays SPD but is another one, and the PCG stalled).
TEST(Checkpoint, RestartBeforeANeighborRebuildContinuesBitIdentically) {
  const Params p = loadParams(kInput, {"system.N=120", "run.output_strain=0.05"});
  Simulation straight(p, generatePacking(p.system));
  SimulationState before;
  int rebuilds = 0;
  for (int k = 0; k < 400 && rebuilds < 3; ++k) {
    const SimulationState s = straight.state();
    const auto list = straight.neighborList().neighbors.data();
    straight.step();
    if (straight.neighborList().neighbors.data() == list || k % 10 == 9) continue;
    ++rebuilds;  // a rebuild at a step that keeps the pivots (refactor_interval 10)
    before = s;
  }
  ASSERT_GE(rebuilds, 1) << "the run must rebuild its neighbor list";
  ASSERT_FALSE(before.pivotInverse.empty()) << "the checkpoint must carry a factorization";
  Simulation restarted(p, configurationOf(before));
  restarted.restore(before);
  // The reference: the same state without the kept factorization (refactors at the rebuild).
  SimulationState bare = before;
  bare.pivotInverse.clear(), bare.pivots.clear(), bare.pivotLayout = -1;
  Simulation refactored(p, configurationOf(bare));
  refactored.restore(bare);
  for (int k = 0; k < 5; ++k) {
    const StepInfo a = refactored.step(), b = restarted.step();
    ASSERT_EQ(a.dt, b.dt) << "step " << k;
    ASSERT_EQ(a.cgIterations, b.cgIterations) << "step " << k;
  }
}

TEST(Checkpoint, RoundTripsTheRunBookkeeping) {
  const fs::path dir = test::scratchDir("checkpoint_roundtrip");
  Checkpoint c;
  c.input = "[system]\nN = 3\n";
  c.threads = 7;
  c.backend = "OpenMP";
  c.sim.radius = {1, 1.4, 1};
  c.sim.x = {0.1, 0.2, 0.3, 1, 2, 3, 4, 5, 6};
  c.sim.offsets = {0, 0, 0, 0};
  c.sim.W.assign(18, 0.5);
  c.run.total.time = 1.5, c.run.total.steps = 12, c.run.total.part[kHydro].xy = -3.25;
  c.run.steady.part[kContact].yz = 2.5, c.run.interval.maxOverlap = 0.01;
  c.run.samples.eta = {1, 2, 3}, c.run.samples.time = {0.1, 0.2, 0.3};
  c.run.startStrain = 0.5, c.run.nextOutput = 0.55, c.run.nextCheckpoint = 1.0;
  c.run.seriesBytes = 12345, c.run.frames = 9, c.run.wallSeconds = 77, c.run.jammed = 1;
  const std::string path = (dir / "c.h5").string();
  writeCheckpoint(path, c);
  const Checkpoint r = readCheckpoint(path);
  EXPECT_EQ(r.input, c.input);
  EXPECT_EQ(r.threads, 7);
  EXPECT_EQ(r.backend, "OpenMP");
  EXPECT_EQ(r.sim.x, c.sim.x);
  EXPECT_EQ(r.run.total.time, 1.5);
  EXPECT_EQ(r.run.total.steps, 12);
  EXPECT_EQ(r.run.total.part[kHydro].xy, -3.25);
  EXPECT_EQ(r.run.steady.part[kContact].yz, 2.5);
  EXPECT_EQ(r.run.interval.maxOverlap, 0.01);
  EXPECT_EQ(r.run.samples.eta, c.run.samples.eta);
  EXPECT_EQ(r.run.samples.time, c.run.samples.time);
  EXPECT_EQ(r.run.nextCheckpoint, 1.0);
  EXPECT_EQ(r.run.seriesBytes, 12345);
  EXPECT_EQ(r.run.frames, 9);
  EXPECT_EQ(r.run.wallSeconds, 77);
  EXPECT_EQ(r.run.jammed, 1);
}

TEST(Checkpoint, AnInterruptedWriteNeverReplacesTheGoodCheckpoint) {
  const fs::path dir = test::scratchDir("checkpoint_atomic");
  const std::string path = (dir / "checkpoint.h5").string();
  Checkpoint good;
  good.input = "good";
  good.sim.radius = {1};
  good.sim.x = {1, 2, 3};
  good.sim.offsets = {0, 0};
  writeCheckpoint(path, good);
  // A writer killed midway leaves a torn temporary beside the good file, never in its place.
  const std::string valid = slurp(path);
  std::ofstream(path + ".tmp", std::ios::binary) << valid.substr(0, valid.size() / 2);
  EXPECT_EQ(readCheckpoint(path).input, "good");
  // A torn file itself is refused with its name, not half read.
  try {
    readCheckpoint(path + ".tmp");
    ADD_FAILURE() << "a torn checkpoint was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint.h5.tmp"), std::string::npos) << e.what();
  }
  // The next write goes through the stale temporary.
  Checkpoint next = good;
  next.input = "next";
  writeCheckpoint(path, next);
  EXPECT_EQ(readCheckpoint(path).input, "next");
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(Checkpoint, SigtermAtARandomMomentThenRestartReproducesTheStraightRun) {
  const fs::path dir = test::scratchDir("checkpoint_sigterm");
  const std::string straight = (dir / "straight").string(), killed = (dir / "killed").string();
  const std::string common = kInput + kSmall + " --set run.strain=0.2";
  ASSERT_EQ(shell("run " + common + " --out " + straight).status, 0);
  // SIGTERM at a random step: 0–40 ms after the run's first progress line (printed at its
  // first output, 0.05 of its 0.2 strain, the handler long in place), well inside the rest
  // (~230 ms here, more on a slower machine). Timed from the start instead, as a share of
  // another run's duration, it could land in start-up or after the end.
  const unsigned seed = std::random_device{}();
  std::mt19937 rng(seed);
  const double delay = std::uniform_real_distribution<double>(0, 0.04)(rng);
  const std::string log = killed + ".log";
  const test::Outcome k = test::sh(fmt::format(
      "{} run {} --out {} >{} 2>&1 & pid=$!; "
      "until grep -q '^strain ' {} || ! kill -0 $pid 2>/dev/null; do sleep 0.002; done; "
      "sleep {:.3f}; kill -TERM $pid; wait $pid; echo \"rc=$?\"; cat {}",
      SHEARJAM_BINARY, common, killed, log, log, delay, log));
  ASSERT_NE(k.output.find("rc=143"), std::string::npos)
      << "seed " << seed << ", " << delay << " s after the first progress line"
      << ": the run must stop on SIGTERM\n"
      << k.output;
  ASSERT_NE(k.output.find("checkpoint written"), std::string::npos) << k.output;
  EXPECT_FALSE(fs::exists(fs::path(killed) / "summary.json"));
  const test::Outcome r = shell("run " + common + " --restart " + killed);
  // where it was killed (the killed run's log says at which strain its checkpoint was written)
  const std::string killedAt = fmt::format(
      "seed {}, {:.3f} s after the first progress line; killed run:\n{}", seed, delay, k.output);
  ASSERT_EQ(r.status, 0) << r.output << killedAt;
  expectSameRun(straight, killed, killedAt);
}

TEST(Checkpoint, RestartWithALargerStrainExtendsTheRun) {
  // 0.1, then --restart with run.strain = 0.2: the same as 0.2 straight.
  const fs::path dir = test::scratchDir("checkpoint_extend");
  const std::string straight = (dir / "straight").string(), parts = (dir / "parts").string();
  ASSERT_EQ(shell("run " + kInput + kSmall + " --set run.strain=0.2 --out " + straight).status, 0);
  ASSERT_EQ(shell("run " + kInput + kSmall + " --set run.strain=0.1 --out " + parts).status, 0);
  const test::Outcome r = shell("run " + kInput + kSmall + " --set run.strain=0.2 --restart " +
                                parts + "/checkpoint.h5");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(slurp(fs::path(straight) / "series.csv"), slurp(fs::path(parts) / "series.csv"));
  EXPECT_EQ(withoutWallTime(slurp(fs::path(straight) / "summary.json")),
            withoutWallTime(slurp(fs::path(parts) / "summary.json")));
}

TEST(Checkpoint, ARestartKeepsTheCheckpointsValueOfAKeyItsInputLeavesOut) {
  // A run started under error_model "smooth", spring_onset and spring_release "free" (the
  // defaults before sessions 30, 32 and 33) continues under them when the restart's input leaves
  // the keys out: the same series as straight under them (which today's defaults do not give here:
  // frictional, so its steps differ). A value given that differs from the checkpoint's is still
  // refused.
  const fs::path dir = test::scratchDir("checkpoint_defaults");
  const std::string straight = (dir / "straight").string(), parts = (dir / "parts").string(),
                    cones = (dir / "cones").string();
  const std::string smooth =
      " --set integrator.error_model=smooth --set integrator.spring_onset=free"
      " --set integrator.spring_release=free";
  ASSERT_EQ(
      shell("run " + kInput + kSmall + smooth + " --set run.strain=0.2 --out " + straight).status,
      0);
  ASSERT_EQ(shell("run " + kInput + kSmall + " --set run.strain=0.2 --out " + cones).status, 0);
  ASSERT_NE(slurp(fs::path(straight) / "series.csv"), slurp(fs::path(cones) / "series.csv"))
      << "the two step controls must differ here for the test to say something";
  ASSERT_EQ(
      shell("run " + kInput + kSmall + smooth + " --set run.strain=0.1 --out " + parts).status, 0);
  const test::Outcome refused = shell("run " + kInput + kSmall +
                                      " --set integrator.error_model=stiff --set run.strain=0.2 "
                                      "--restart " +
                                      parts);
  EXPECT_NE(refused.status, 0);
  EXPECT_NE(refused.output.find("error_model differs"), std::string::npos) << refused.output;
  const test::Outcome r =
      shell("run " + kInput + kSmall + " --set run.strain=0.2 --restart " + parts);
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* key :
       {"error_model = \"smooth\"", "spring_onset = \"free\"", "spring_release = \"free\""})
    EXPECT_NE(r.output.find(std::string("integrator.") + key + " as the checkpoint's run"),
              std::string::npos)
        << r.output;
  EXPECT_EQ(slurp(fs::path(straight) / "series.csv"), slurp(fs::path(parts) / "series.csv"));
  EXPECT_NE(slurp(fs::path(parts) / "input.toml").find("error_model = 'smooth'"), std::string::npos)
      << "input.toml holds what the run continued with";
}

TEST(Checkpoint, ARestartMayDifferFromItsCheckpointOnlyInKeysItsRunNeverReads) {
  // A checkpoint of an Euler run written under the old defaults (stages 6, tolerance 1e-5,
  // both unread by Euler) resumes under today's (stages "auto", tolerance 1e-3); a key the run
  // reads must match, and rkc reads its stages.
  Params old = parseParams("[integrator]\nmethod = \"euler\"\n", "old.toml");
  old.integrator.stages = 6, old.integrator.tolerance = 1e-5;
  const Params now = parseParams("[integrator]\nmethod = \"euler\"\n", "now.toml");
  EXPECT_NO_THROW(requireSameInput(now, toToml(old), "c.h5"));
  Params longer = now;
  longer.integrator.disp_max = 2e-3;
  EXPECT_THROW(requireSameInput(longer, toToml(old), "c.h5"), InputError);
  Params rkc = parseParams("", "old.toml");
  rkc.integrator.stages = 6;
  EXPECT_THROW(requireSameInput(parseParams("", "now.toml"), toToml(rkc), "c.h5"), InputError);
}

TEST(Checkpoint, OutputDirectoryHoldingARunIsProtected) {
  const fs::path dir = test::scratchDir("checkpoint_protect");
  const std::string out = (dir / "run").string();
  const std::string args = kInput + kSmall + " --set run.strain=0.06";
  ASSERT_EQ(shell("run " + args + " --out " + out).status, 0);
  const std::string series = slurp(fs::path(out) / "series.csv");
  // A finished run.
  test::Outcome o = shell("run " + args + " --out " + out);
  EXPECT_EQ(o.status, 1);
  EXPECT_NE(o.output.find("--restart"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("--force"), std::string::npos) << o.output;
  EXPECT_EQ(slurp(fs::path(out) / "series.csv"), series) << "nothing was touched";
  // An interrupted one (a checkpoint, no summary) is protected too.
  fs::remove(fs::path(out) / "summary.json");
  EXPECT_EQ(shell("run " + args + " --out " + out).status, 1);
  EXPECT_EQ(slurp(fs::path(out) / "series.csv"), series);
  // A restart may not change the physics, and continues in its own directory.
  o = shell("run " + args + " --set physics.mu_s=2 --restart " + out);
  EXPECT_EQ(o.status, 1);
  EXPECT_NE(o.output.find("physics.mu_s"), std::string::npos) << o.output;
  o = shell("run " + args + " --restart " + out + " --out " + (dir / "elsewhere").string());
  EXPECT_EQ(o.status, 1);
  EXPECT_NE(o.output.find("own directory"), std::string::npos) << o.output;
  EXPECT_EQ(slurp(fs::path(out) / "series.csv"), series);
  // --force replaces it.
  o = shell("run " + args + " --set run.output_strain=0.025 --out " + out + " --force");
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(slurp(fs::path(out) / "series.csv"), series);
}

TEST(Checkpoint, ADamagedTrajectoryIsSetAsideAndTheRunGoesOn) {
  // A trajectory a kill left unreadable (here its superblock overwritten): the restart keeps it
  // as trajectory.damaged.h5, says so, and goes on with a new trajectory from the checkpoint;
  // the series and summary are the straight run's.
  const fs::path dir = test::scratchDir("checkpoint_damaged_trajectory");
  const std::string straight = (dir / "straight").string(), damaged = (dir / "damaged").string();
  ASSERT_EQ(shell("run " + kInput + kSmall + " --set run.strain=0.2 --out " + straight).status, 0);
  ASSERT_EQ(shell("run " + kInput + kSmall + " --set run.strain=0.1 --out " + damaged).status, 0);
  const fs::path trajectory = fs::path(damaged) / "trajectory.h5";
  const auto bytes = fs::file_size(trajectory);
  {
    std::fstream f(trajectory, std::ios::in | std::ios::out | std::ios::binary);
    const std::string garbage(64, '\x5a');
    f.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
  }
  const test::Outcome r =
      shell("run " + kInput + kSmall + " --set run.strain=0.2 --restart " + damaged);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("cannot be continued"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("new trajectory starts"), std::string::npos) << r.output;
  const fs::path aside = fs::path(damaged) / "trajectory.damaged.h5";
  ASSERT_TRUE(fs::exists(aside)) << "the damaged file is kept, not deleted";
  EXPECT_EQ(fs::file_size(aside), bytes);
  EXPECT_EQ(slurp(fs::path(straight) / "series.csv"), slurp(fs::path(damaged) / "series.csv"));
  EXPECT_EQ(withoutWallTime(slurp(fs::path(straight) / "summary.json")),
            withoutWallTime(slurp(fs::path(damaged) / "summary.json")));
  h5::Handle f = h5::openFile(trajectory.string(), h5::Mode::Read);
  std::vector<hsize_t> dims;
  h5::readArray<double>(f, "observables/eta_r/value", &dims);
  EXPECT_EQ(dims[0], 2u) << "the frames of strain 0.15 and 0.2";
}

TEST(Checkpoint, RestartWithoutTheTrajectoryContinuesTheSeries) {
  // A run moved with only its small files (series.csv, checkpoint.h5): the series and summary
  // go on as in the straight run; a new trajectory holds the frames from the checkpoint on.
  const fs::path dir = test::scratchDir("checkpoint_no_trajectory");
  const std::string straight = (dir / "straight").string(), moved = (dir / "moved").string();
  ASSERT_EQ(shell("run " + kInput + kSmall + " --set run.strain=0.2 --out " + straight).status, 0);
  ASSERT_EQ(shell("run " + kInput + kSmall + " --set run.strain=0.1 --out " + moved).status, 0);
  fs::remove(fs::path(moved) / "trajectory.h5");
  fs::remove(fs::path(moved) / "trajectory.xdmf");
  const test::Outcome r =
      shell("run " + kInput + kSmall + " --set run.strain=0.2 --restart " + moved);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("a new trajectory starts"), std::string::npos) << r.output;
  EXPECT_EQ(slurp(fs::path(straight) / "series.csv"), slurp(fs::path(moved) / "series.csv"));
  EXPECT_EQ(withoutWallTime(slurp(fs::path(straight) / "summary.json")),
            withoutWallTime(slurp(fs::path(moved) / "summary.json")));
  h5::Handle f = h5::openFile((fs::path(moved) / "trajectory.h5").string(), h5::Mode::Read);
  std::vector<hsize_t> dims;
  h5::readArray<double>(f, "observables/eta_r/value", &dims);
  EXPECT_EQ(dims[0], 2u) << "the frames of strain 0.15 and 0.2";
}

namespace {

/// Every dataset of an HDF5 file (full paths), found by walking its groups.
void listDatasets(hid_t loc, const std::string& prefix, std::vector<std::string>& out) {
  H5G_info_t info;
  if (H5Gget_info(loc, &info) < 0) return;
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    char name[256];
    if (H5Lget_name_by_idx(loc, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name,
                           H5P_DEFAULT) < 0)
      continue;
    h5::Handle object(H5Oopen(loc, name, H5P_DEFAULT), H5Oclose, name);
    if (H5Iget_type(object) == H5I_DATASET) out.push_back(prefix + name);
    if (H5Iget_type(object) == H5I_GROUP) listDatasets(object, prefix + name + "/", out);
  }
}

/// A checkpoint of a short frictional run (springs, contacts and a factorization in it).
Checkpoint shortRunCheckpoint() {
  const Params p = frictionalParams("stress");
  Simulation sim(p, generatePacking(p.system));
  for (int k = 0; k < 20; ++k) sim.step();
  Checkpoint c;
  c.input = toToml(p);
  c.sim = sim.state();
  c.run.samples.eta = {1, 2, 3};
  c.threads = 1;
  c.backend = "Serial";
  return c;
}

void writeBytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

/// What readCheckpoint says of a file ("" if it accepts it).
std::string refusal(const fs::path& p) {
  try {
    readCheckpoint(p.string());
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// One flipped bit in the data of any dataset (found on disk with H5Dget_offset: the data, not
// the metadata), which HDF5 itself reads without complaint, is refused by the seal before HDF5
// opens the file; resealed (as if the damage had happened before the seal), by the dataset's
// own checksum, naming file and dataset.
TEST(Checkpoint, FlippedDataBytesInAnyDatasetAreRefusedByName) {
  const fs::path dir = test::scratchDir("checkpoint_flip");
  const fs::path good = dir / "checkpoint.h5", bad = dir / "damaged.h5";
  writeCheckpoint(good.string(), shortRunCheckpoint());
  const std::string bytes = slurp(good);
  std::vector<std::string> sets;
  {
    h5::Handle f = h5::openFile(good.string(), h5::Mode::Read);
    listDatasets(f, "/", sets);
  }
  int flipped = 0;
  for (const std::string& set : sets) {
    haddr_t offset;
    hsize_t size;
    {
      h5::Handle f = h5::openFile(good.string(), h5::Mode::Read);
      h5::Handle d = h5::openDataset(f, set);
      offset = H5Dget_offset(d), size = H5Dget_storage_size(d);
    }
    if (offset == HADDR_UNDEF || size == 0) continue;  // an empty dataset: no data on disk
    ASSERT_LE(offset + size, bytes.size()) << set;
    std::string damaged = bytes;
    damaged[offset + size / 2] ^= 0x10;
    writeBytes(bad, damaged);
    {  // HDF5 reads the damaged file: only the checksum can tell
      h5::Handle fg = h5::openFile(good.string(), h5::Mode::Read);
      h5::Handle fb = h5::openFile(bad.string(), h5::Mode::Read);
      EXPECT_NE(h5::readArray<double>(fg, set), h5::readArray<double>(fb, set))
          << set << ": the flip must land in the data";
    }
    const std::string sealed = refusal(bad);
    EXPECT_NE(sealed.find(bad.string() + ": damaged"), std::string::npos) << set << ": " << sealed;
    sealCheckpoint(bad.string());
    const std::string why = refusal(bad);
    EXPECT_NE(why.find(bad.string()), std::string::npos) << set << ": " << why;
    EXPECT_NE(why.find("dataset " + set + " fails its checksum"), std::string::npos)
        << set << ": " << why;
    ++flipped;
  }
  EXPECT_GE(flipped, 30) << "of " << sets.size() << " datasets";
  // The attributes too: one character of the stored input.
  const size_t at = bytes.find("[system]");
  ASSERT_NE(at, std::string::npos);
  std::string damaged = bytes;
  damaged[at + 1] = 'S';
  writeBytes(bad, damaged);
  EXPECT_NE(refusal(bad).find(bad.string() + ": damaged"), std::string::npos) << refusal(bad);
  sealCheckpoint(bad.string());
  EXPECT_NE(refusal(bad).find("attributes (input, threads, backend) fail their checksum"),
            std::string::npos)
      << refusal(bad);
  EXPECT_EQ(refusal(good), "") << "the intact file is read";
}

// The seal (formats 3 and 4) refuses a cut or changed file before HDF5 parses it (a corrupt
// attribute header overflowed a heap buffer inside libhdf5 1.10.8's H5O attribute decoding under
// fuzz_checkpoint); a format-4 file without its seal is refused; an unsealed format-2 file (the
// fuzz seed written before the seal) is read as before.
TEST(Checkpoint, SealRefusesACutOrChangedFileBeforeHdf5ReadsIt) {
  const fs::path dir = test::scratchDir("checkpoint_seal");
  const fs::path good = dir / "checkpoint.h5", bad = dir / "damaged.h5";
  writeCheckpoint(good.string(), shortRunCheckpoint());
  const std::string bytes = slurp(good);
  ASSERT_GT(bytes.size(), 1024u);
  EXPECT_EQ(bytes.substr(512, 4), "\x89HDF") << "HDF5's superblock after the 512-byte seal";
  writeBytes(bad, bytes.substr(0, bytes.size() - 1));
  EXPECT_NE(refusal(bad).find(bad.string() + ": damaged"), std::string::npos) << refusal(bad);
  std::string changed = bytes;
  changed[520] ^= 0x01;  // inside the superblock: HDF5 would read it first
  writeBytes(bad, changed);
  EXPECT_NE(refusal(bad).find(bad.string() + ": damaged"), std::string::npos) << refusal(bad);
  std::string unsealed = bytes;
  std::fill(unsealed.begin(), unsealed.begin() + 512, '\0');
  writeBytes(bad, unsealed);
  EXPECT_NE(refusal(bad).find("format 4 without its seal"), std::string::npos) << refusal(bad);
  const std::string legacy =
      std::string(SHEARJAM_SOURCE_DIR) + "/fuzz/corpus/checkpoint/n30-stress-format2.h5";
  EXPECT_EQ(slurp(legacy).substr(0, 4), "\x89HDF") << "no seal";
  EXPECT_EQ(refusal(legacy), "") << "format 2 is read";
  EXPECT_EQ(refusal(good), "");
}

namespace {
/// A copy, in `dir`, of the fuzz corpus's format-2 checkpoint (the packed layout of formats 1–3),
/// made format 1 (no checksums) when `format1`, so that a test may rewrite its arrays.
fs::path legacyCheckpoint(const fs::path& dir, bool format1) {
  const fs::path path = dir / "legacy.h5";
  fs::copy_file(std::string(SHEARJAM_SOURCE_DIR) + "/fuzz/corpus/checkpoint/n30-stress-format2.h5",
                path, fs::copy_options::overwrite_existing);
  if (format1) {
    h5::Handle f = h5::openFile(path.string(), h5::Mode::ReadWrite);
    std::vector<std::string> sets;
    listDatasets(f, "/", sets);
    for (const std::string& set : sets) H5Adelete(h5::openDataset(f, set), "fnv1a64");
    H5Adelete(f, "attributes_fnv1a64");
    h5::setAttribute(f, "format_version", std::vector<int>{1});
  }
  return path;
}

/// readCheckpoint of a format-1 file, its warning swallowed.
Checkpoint readQuietly(const fs::path& path) {
  testing::internal::CaptureStderr();
  try {
    Checkpoint c = readCheckpoint(path.string());
    testing::internal::GetCapturedStderr();
    return c;
  } catch (...) {
    testing::internal::GetCapturedStderr();
    throw;
  }
}
}  // namespace

// Format 1 (before checksums) is read with a warning; a later format with a checksum removed is
// not; a format newer than this build's is refused.
TEST(Checkpoint, ChecksumlessCheckpointsAreReadOnlyAsFormat1) {
  const fs::path dir = test::scratchDir("checkpoint_format1");
  const fs::path path = dir / "checkpoint.h5";
  writeCheckpoint(path.string(), shortRunCheckpoint());
  {  // strip one dataset's checksum
    h5::Handle f = h5::openFile(path.string(), h5::Mode::ReadWrite);
    ASSERT_GE(H5Adelete(h5::openDataset(f, "simulation/particles/radius"), "fnv1a64"), 0);
  }
  sealCheckpoint(path.string());  // the edit is deliberate: only the missing checksum is wrong
  EXPECT_NE(refusal(path).find("dataset /simulation/particles/radius has no checksum"),
            std::string::npos)
      << refusal(path);
  const Checkpoint checked = readCheckpoint(legacyCheckpoint(dir, false).string());
  const fs::path format1 = legacyCheckpoint(dir, true);
  testing::internal::CaptureStderr();
  const Checkpoint back = readCheckpoint(format1.string());
  const std::string warning = testing::internal::GetCapturedStderr();
  EXPECT_NE(warning.find("cannot be checked for damage"), std::string::npos) << warning;
  EXPECT_NE(warning.find(format1.string()), std::string::npos) << warning;
  expectSameState(checked.sim, back.sim);
  EXPECT_EQ(back.input, checked.input);
  writeCheckpoint(path.string(), shortRunCheckpoint());
  {  // a newer format is refused
    h5::Handle f = h5::openFile(path.string(), h5::Mode::ReadWrite);
    h5::setAttribute(f, "format_version", std::vector<int>{5});
  }
  sealCheckpoint(path.string());
  EXPECT_NE(refusal(path).find("format version 5"), std::string::npos) << refusal(path);
}

// The checkpoints of formats 1–3 (each component packed into unnamed arrays) still resume: the
// fuzz corpus's format-2 and format-3 files read, their states write as format 4 and read back
// the same, and a simulation continues from each.
TEST(Checkpoint, OlderFormatsResumeAndRewriteAsNamedDatasets) {
  const fs::path dir = test::scratchDir("checkpoint_older_formats");
  for (const char* name : {"n30-stress-format2.h5", "n30-stress-format3.h5"}) {
    SCOPED_TRACE(name);
    const Checkpoint old =
        readCheckpoint(std::string(SHEARJAM_SOURCE_DIR) + "/fuzz/corpus/checkpoint/" + name);
    ASSERT_GT(old.sim.particles(), 0);
    const fs::path path = dir / "checkpoint.h5";
    writeCheckpoint(path.string(), old);
    const Checkpoint back = readCheckpoint(path.string());
    expectSameState(old.sim, back.sim);
    EXPECT_EQ(back.sim.radius, old.sim.radius);
    EXPECT_EQ(back.sim.offsets, old.sim.offsets);
    EXPECT_EQ(back.sim.displacement, old.sim.displacement);
    EXPECT_EQ(back.run.total.steps, old.run.total.steps);
    EXPECT_EQ(back.run.steady.time, old.run.steady.time);
    for (int p = 0; p < kStressParts; ++p)
      EXPECT_EQ(back.run.interval.part[p].xy, old.run.interval.part[p].xy) << p;
    EXPECT_EQ(back.run.samples.eta, old.run.samples.eta);
    EXPECT_EQ(back.run.nextCheckpoint, old.run.nextCheckpoint);
    EXPECT_EQ(back.run.seriesBytes, old.run.seriesBytes);
    const Params p = parseResolvedInput(old.input, name);
    Simulation sim(p, configurationOf(old.sim));
    sim.restore(old.sim);
    const long steps = sim.steps();
    for (int k = 0; k < 3; ++k) sim.step();
    EXPECT_EQ(sim.steps(), steps + 3);
    EXPECT_GT(sim.strain(), old.sim.strain);
  }
}

// A pair term added later gets a stress part of its own. Format 4 names each part's running
// sums (/run/total/stress_contact, ...): a checkpoint written before the part existed lacks its
// datasets, and its run had none of that stress, so it reads as zero; a dataset this build does
// not know (a newer build's part) is refused rather than dropped. Formats 1–3 packed the parts
// in one array, the new last: fewer read the same way, more are refused.
TEST(Checkpoint, RunningSumsFromBeforeANewStressPartReadWithThatPartAtZero) {
  const fs::path dir = test::scratchDir("checkpoint_fewer_parts");
  const fs::path path = dir / "checkpoint.h5";
  Checkpoint c = shortRunCheckpoint();
  c.run.total.time = 2, c.run.total.strain = 3, c.run.total.maxOverlap = 0.01;
  for (int p = 0; p < kStressParts; ++p) c.run.total.part[p] = Sym3{1.0 + p, 2, 3, 4, 5, 6};
  c.run.samples.time = {0.1, 0.2};
  for (auto& column : c.run.samples.parts) column = {1.5, 2.5};
  const std::string last = std::string("stress_") + kStressPartNames[kStressParts - 1];
  writeCheckpoint(path.string(), c);
  const std::string lastName = kStressPartNames[kStressParts - 1];
  {
    h5::Handle f = h5::openFile(path.string(), h5::Mode::ReadWrite);
    ASSERT_GE(H5Ldelete(h5::openGroup(f, "run/total"), last.c_str(), H5P_DEFAULT), 0);
    for (const char* q : kSym3Components)
      ASSERT_GE(
          H5Ldelete(h5::openGroup(f, "run/samples"), (lastName + "_" + q).c_str(), H5P_DEFAULT), 0);
  }
  sealCheckpoint(path.string());
  Checkpoint back = readCheckpoint(path.string());
  // Its rows had none of that stress either; the other parts' rows are kept.
  for (int q = 0; q < 6; ++q) {
    EXPECT_EQ(back.run.samples.parts[6 * (kStressParts - 1) + q], std::vector<double>(2, 0.0));
    EXPECT_EQ(back.run.samples.parts[q], (std::vector<double>{1.5, 2.5}));
  }
  EXPECT_EQ(back.run.total.time, 2.0);
  for (int p = 0; p < kStressParts - 1; ++p) EXPECT_EQ(back.run.total.part[p].xx, 1.0 + p) << p;
  EXPECT_EQ(back.run.total.part[kStressParts - 1].xx, 0.0);
  EXPECT_EQ(back.run.total.part[kStressParts - 1].yz, 0.0);
  writeCheckpoint(path.string(), c);
  {
    h5::Handle f = h5::openFile(path.string(), h5::Mode::ReadWrite);
    h5::writeArray(h5::openGroup(f, "run/total"), "stress_future", std::vector<double>(6, 1.0),
                   {6});
  }
  sealCheckpoint(path.string());
  EXPECT_NE(refusal(path).find("/run/total/stress_future: not one this build knows"),
            std::string::npos)
      << refusal(path);

  const fs::path legacy = legacyCheckpoint(dir, true);
  auto rewriteSums = [&](int parts) {
    h5::Handle f = h5::openFile(legacy.string(), h5::Mode::ReadWrite);
    std::vector<double> d{2, 3, 0.01};
    for (int p = 0; p < parts; ++p) d.insert(d.end(), {1.0 + p, 2, 3, 4, 5, 6});
    h5::Handle run = h5::openGroup(f, "run");
    EXPECT_GE(H5Ldelete(run, "total_sums", H5P_DEFAULT), 0);
    h5::writeArray(run, "total_sums", d, {d.size()});
  };
  rewriteSums(kStressParts - 1);
  back = readQuietly(legacy);
  EXPECT_EQ(back.run.total.time, 2.0);
  for (int p = 0; p < kStressParts - 1; ++p) EXPECT_EQ(back.run.total.part[p].xx, 1.0 + p) << p;
  EXPECT_EQ(back.run.total.part[kStressParts - 1].xx, 0.0);
  rewriteSums(kStressParts + 1);
  testing::internal::CaptureStderr();
  EXPECT_NE(refusal(legacy).find("malformed running sums"), std::string::npos) << refusal(legacy);
  testing::internal::GetCapturedStderr();
}

namespace {
/// `shearjam ARGS` (output to LOG) as a child process.
class Child {
 public:
  Child(const std::string& args, const std::string& log) {
    const std::string line = fmt::format("exec {} {} >{} 2>&1", SHEARJAM_BINARY, args, log);
    pid_ = fork();
    if (pid_ == 0) {
      execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  bool running() {
    if (!exited_ && waitpid(pid_, &status_, WNOHANG) == pid_) exited_ = true;
    return !exited_;
  }
  /// SIGKILL unless it has ended; true if the signal ended it.
  bool kill() {
    if (running()) ::kill(pid_, SIGKILL);
    if (!exited_) waitpid(pid_, &status_, 0), exited_ = true;
    return WIFSIGNALED(status_) && WTERMSIG(status_) == SIGKILL;
  }

 private:
  pid_t pid_;
  int status_ = 0;
  bool exited_ = false;
};
}  // namespace

// SIGKILL (no handler, no last checkpoint) twice: first while a checkpoint is being written
// (its temporary on disk), then at a random moment of the restarted run. Each time the last
// checkpoint is intact, and the twice restarted run ends bit-identical to the straight one.
TEST(Checkpoint, SigkillDuringACheckpointWriteAndAtRandomThenRestartReproducesTheStraightRun) {
  const fs::path dir = test::scratchDir("checkpoint_sigkill");
  const std::string straight = (dir / "straight").string(), killed = (dir / "killed").string();
  // kSmall with a checkpoint at every output (0.05 of strain): three writes to catch.
  const std::string common = kInput +
                             " --set system.N=120 --set run.output_strain=0.05"
                             " --set run.checkpoint_strain=0.05 --set run.transient_strain=0.05"
                             " --set run.strain=0.2 --set run.strain_max=0";
  ASSERT_EQ(shell("run " + common + " --out " + straight).status, 0);
  const fs::path checkpoint = fs::path(killed) / "checkpoint.h5";
  const fs::path tmp = fs::path(killed) / "checkpoint.h5.tmp";
  const std::string log = killed + ".log";

  // 1. Once the first checkpoint is there, kill when the next one's temporary appears.
  fs::create_directories(killed);
  {
    Child run("run " + common + " --out " + killed, log);
    while (!fs::exists(checkpoint) && run.running()) usleep(200);
    while (!fs::exists(tmp) && run.running()) sched_yield();
    ASSERT_TRUE(run.kill()) << "no checkpoint write was caught\n" << slurp(log);
  }
  ASSERT_EQ(refusal(checkpoint), "")
      << "the last checkpoint must survive a SIGKILL in the next write";
  const double strainAtKill = readCheckpoint(checkpoint.string()).sim.strain;
  EXPECT_LT(strainAtKill, 0.2 - 1e-9) << "killed before the end";

  // 2. Restart, and kill that run at a random moment 0-60 ms after its first progress line.
  const unsigned seed = std::random_device{}();
  std::mt19937 rng(seed);
  const double delay = std::uniform_real_distribution<double>(0, 0.06)(rng);
  const std::string context = fmt::format(
      "\nseed {}: first kill during the checkpoint write after strain {:.4f}, second {:.3f} s "
      "after the restarted run's first progress line",
      seed, strainAtKill, delay);
  bool secondKilled = false;
  {
    Child run("run " + common + " --restart " + killed, log);
    while (slurp(log).find("strain ") == std::string::npos && run.running()) usleep(500);
    usleep(static_cast<useconds_t>(delay * 1e6));
    secondKilled = run.kill();
  }
  ASSERT_EQ(refusal(checkpoint), "") << context;

  // 3. Run it to the end (unless the second run had ended before its kill).
  if (secondKilled) {
    const test::Outcome r = shell("run " + common + " --restart " + killed);
    ASSERT_EQ(r.status, 0) << r.output << context;
  }
  EXPECT_TRUE(fs::exists(fs::path(killed) / "summary.json")) << context;
  expectSameRun(straight, killed, context);
}
