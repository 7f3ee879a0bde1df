// SPDX-License-Identifier: BSD-3-Clause
// Input parsing: every key, defaults, overrides, and errors that name file, key and allowed range.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>

#include "Shell.hpp"
#include "config/KeyTable.hpp"
#include "config/Params.hpp"
#include "config/Sweep.hpp"

using namespace shearjam;

namespace {
std::string errorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parseParams(text, "in.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Params, InterfaceExampleParses) {
  const Params p = parseParams(R"(
[system]
N = 250
phi = 0.45
size_ratio = 1.4
small_volume_fraction = 0.5
seed = 7
[physics]
mu_s = "inf"
mu_r = 0.5
F0 = 1.0
debye_length = 0.01
kn = 2000
kt_ratio = 0.5
kr_ratio = 0.5
lub_cutoff = 0.5
lub_regularization = 1e-3
[shear]
control = "stress"
stress = 100.0
rate = 1.0
[run]
strain = 3.0
transient_strain = 1.0
output_strain = 0.05
checkpoint_strain = 0.5
)",
                               "in.toml");
  EXPECT_EQ(p.system.N, 250);
  EXPECT_DOUBLE_EQ(p.system.phi, 0.45);
  EXPECT_EQ(p.system.seed, 7);
  EXPECT_EQ(p.physics.mu_s, kInfinity);
  EXPECT_DOUBLE_EQ(p.physics.mu_r, 0.5);
  EXPECT_DOUBLE_EQ(p.physics.kn, 2000.0);
  EXPECT_FALSE(p.physics.knAuto());
  EXPECT_TRUE(p.shear.stressControlled());
  EXPECT_DOUBLE_EQ(p.shear.stress, 100.0);
  EXPECT_DOUBLE_EQ(p.run.strain, 3.0);
}

TEST(Params, DefaultsAreValidAndAutoStiffness) {
  const Params p = parseParams("", "empty.toml");
  EXPECT_EQ(p.system.N, 500);
  EXPECT_TRUE(p.physics.knAuto());
  // Issue 22's default: rkc with its stages chosen per step, error-controlled steps at 1e-3 a.
  EXPECT_EQ(p.integrator.method, choice::Method::Rkc);
  EXPECT_TRUE(p.integrator.autoStages());
  EXPECT_TRUE(p.integrator.errorControlled());
  EXPECT_DOUBLE_EQ(p.integrator.tolerance, 1e-3);
  EXPECT_DOUBLE_EQ(p.integrator.disp_max, 0.05);
}

TEST(Params, AnInputThatNamesItsMethodOrStepRuleKeepsWhatItRanWithBeforeRkcBecameTheDefault) {
  struct Case {
    std::string text, method, step;
    double dispMax;
  };
  const std::vector<Case> cases = {
      {"[integrator]\nmethod = \"euler\"\n", "euler", "displacement", 1e-3},
      {"[integrator]\nmethod = \"midpoint\"\n", "midpoint", "displacement", 1e-3},
      {"[integrator]\nmethod = \"midpoint\"\ndisp_max = 5e-4\n", "midpoint", "displacement", 5e-4},
      {"[integrator]\nstep = \"displacement\"\n", "euler", "displacement", 1e-3},
      {"[integrator]\nmethod = \"midpoint\"\nstep = \"error\"\n", "midpoint", "error", 0.05},
      {"[integrator]\nmethod = \"rkc\"\n", "rkc", "error", 0.05},
      {"[integrator]\ntolerance = 3e-4\n", "rkc", "error", 0.05},
  };
  for (const Case& c : cases) {
    const Params p = parseParams(c.text, "in.toml");
    EXPECT_EQ(choice::name(p.integrator.method), c.method) << c.text;
    EXPECT_EQ(choice::name(p.integrator.step), c.step) << c.text;
    EXPECT_DOUBLE_EQ(p.integrator.disp_max, c.dispMax) << c.text;
  }
  // --set overrides count as given, like the file's keys.
  const Params p = parseParams("", "in.toml", {"integrator.method=midpoint"});
  EXPECT_EQ(p.integrator.step, choice::StepRule::Displacement);
  EXPECT_DOUBLE_EQ(p.integrator.disp_max, 1e-3);
}

TEST(Params, BareTomlInfinityAccepted) {
  const Params p = parseParams("[physics]\nmu_s = inf\nmu_r = inf\n", "in.toml");
  EXPECT_EQ(p.physics.mu_s, kInfinity);
  EXPECT_EQ(p.physics.mu_r, kInfinity);
}

TEST(Params, UnknownKeySuggestsTheNearest) {
  const std::string e = errorOf("[physics]\nmu_S = 1\n");
  EXPECT_NE(e.find("in.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'physics.mu_S'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'physics.mu_s'"), std::string::npos) << e;
  EXPECT_NE(errorOf("[sytem]\nN = 3\n").find("did you mean"), std::string::npos);
}

TEST(Params, WrongTypeNamesKeyAndExpectation) {
  const std::string e = errorOf("[system]\nN = \"many\"\n");
  EXPECT_NE(e.find("system.N"), std::string::npos) << e;
  EXPECT_NE(e.find("an integer in [2, 1e+08]"), std::string::npos) << e;
  EXPECT_NE(errorOf("[system]\nN = 2.5\n").find("expected an integer"), std::string::npos);
  EXPECT_NE(errorOf("[shear]\ncontrol = 3\n").find("one of \"stress\" \"rate\""),
            std::string::npos);
}

TEST(Params, OutOfRangeNamesTheInterval) {
  const std::string e = errorOf("[system]\nphi = 0.9\n");
  EXPECT_NE(e.find("in.toml: system.phi = 0.9: out of range"), std::string::npos) << e;
  EXPECT_NE(e.find("(0, 0.74)"), std::string::npos) << e;
  EXPECT_NE(errorOf("[physics]\nmu_s = -1\n").find("or \"inf\""), std::string::npos);
  EXPECT_NE(errorOf("[physics]\nkn = \"soft\"\n").find("or \"auto\""), std::string::npos);
  EXPECT_NE(errorOf("[integrator]\nmethod = \"rk4\"\n").find("\"euler\" \"midpoint\""),
            std::string::npos);
  EXPECT_EQ(errorOf("[physics]\nrepulsion_scaling = \"lfdem\"\n"), "");
  EXPECT_NE(errorOf("[physics]\nrepulsion_scaling = \"reduced\"\n")
                .find("physics.repulsion_scaling = \"reduced\""),
            std::string::npos);
  EXPECT_NE(errorOf("[physics]\nrepulsion_scaling = \"reduced\"\n")
                .find("\"plain\" \"derjaguin\" \"lfdem\""),
            std::string::npos);
}

TEST(Params, SyntaxErrorGivesLine) {
  const std::string e = errorOf("[system]\nN = = 3\n");
  EXPECT_NE(e.find("in.toml:2:"), std::string::npos) << e;
}

TEST(Params, CrossKeyChecks) {
  EXPECT_NE(errorOf("[physics]\nF0 = 0\n").find("shear.control = \"rate\""), std::string::npos);
  EXPECT_EQ(errorOf("[physics]\nF0 = 0\n[shear]\ncontrol = \"rate\"\n"), "");
  EXPECT_NE(errorOf("[physics]\nmu_r = 0.5\nkr_ratio = 0\n").find("physics.kr_ratio"),
            std::string::npos);
  EXPECT_NE(errorOf("[run]\nstrain = 1\ntransient_strain = 2\n").find("run.transient_strain"),
            std::string::npos);
  EXPECT_NE(errorOf("[run]\nstrain = 3\nstrain_max = 2\n").find("run.strain_max = 2 must be 0"),
            std::string::npos);
  EXPECT_EQ(errorOf("[run]\nstrain = 3\nstrain_max = 3\n"), "");
  EXPECT_NE(errorOf("[physics]\nkn_softening = \"transient\"\n[run]\ntransient_strain = \"auto\"\n")
                .find("physics.kn_softening = \"transient\" needs a numeric run.transient_strain"),
            std::string::npos);
  EXPECT_EQ(errorOf("[physics]\nkn_softening = \"transient\"\n"), "");
}

TEST(Params, OverridesApplyInOrder) {
  const Params p = parseParams("[physics]\nmu_r = 0.1\n", "in.toml",
                               {"physics.mu_r=0.5", "shear.control=rate", "physics.mu_s=inf",
                                "system.N=2000", "physics.kn=auto", "shear.control=\"stress\""});
  EXPECT_DOUBLE_EQ(p.physics.mu_r, 0.5);
  EXPECT_EQ(p.physics.mu_s, kInfinity);
  EXPECT_EQ(p.system.N, 2000);
  EXPECT_TRUE(p.physics.knAuto());
  EXPECT_TRUE(p.shear.stressControlled());
}

TEST(Params, BadOverridesAreNamed) {
  EXPECT_NE(errorOf("", {"physics.mu=1"}).find("--set physics.mu=1: unknown key 'physics.mu'"),
            std::string::npos);
  EXPECT_NE(errorOf("", {"physics.mu_s"}).find("expected section.key=value"), std::string::npos);
  EXPECT_NE(errorOf("", {"system.phi=1.5"}).find("out of range"), std::string::npos);
  EXPECT_NE(errorOf("", {"physics.F0=0"}).find("with --set overrides"), std::string::npos);
}

TEST(Params, ResolvedInputRoundTrips) {
  const Params p = parseParams("", "in.toml", {"physics.mu_s=inf", "system.N=123"});
  const std::string toml = toToml(p);
  const Params q = parseParams(toml, "resolved.toml");
  EXPECT_EQ(toToml(q), toml);
  EXPECT_EQ(q.system.N, 123);
  EXPECT_EQ(q.physics.mu_s, kInfinity);
  const std::string json = toJson(p);
  EXPECT_NE(json.find("\"mu_s\" : \"inf\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"kn\" : \"auto\""), std::string::npos) << json;
}

TEST(Params, ARestartTakesTheKeysItsInputLeavesOutFromTheCheckpointsRun) {
  // The checkpoint's run: integrator.error_model "smooth" (the default before session 30),
  // mu_s 0.5, N 200, strain 2. Today's input names N, strain and mu_r only.
  Params run = parseParams("", "old.toml",
                           {"integrator.error_model=smooth", "physics.mu_s=0.5", "system.N=200"});
  run.run.strain = 2;
  Params requested =
      parseParams("[system]\nN = 200\n[physics]\nmu_r = 0.1\n", "now.toml", {"run.strain=3"});
  requested.physics.kn = 7e3;  // set in code after parsing: what it holds now is meant
  std::vector<std::string> kept;
  const Params p = continuedParams(requested, run, &kept);
  EXPECT_EQ(p.integrator.error_model, choice::ErrorModel::Smooth) << "left out: the checkpoint's";
  EXPECT_EQ(p.physics.mu_s, 0.5) << "left out: the checkpoint's";
  EXPECT_EQ(p.physics.mu_r, 0.1) << "given: today's (requireSameInput then compares it)";
  EXPECT_EQ(p.physics.kn, 7e3) << "set in code: today's";
  EXPECT_EQ(p.run.strain, 3) << "a restart may extend the run";
  EXPECT_EQ(p.run.strain_max, requested.run.strain_max);
  const std::vector<std::string> told = {"integrator.error_model = \"smooth\"",
                                         "physics.mu_s = 0.5"};
  EXPECT_EQ(kept, told) << "each key that differs from today's value is told";
  // A key left out that the keys given imply (physics.conventions sets slip_bound): a
  // checkpoint written before the key existed ran "friction", and goes on so.
  std::string oldLfdem = toToml(parseParams("[physics]\nconventions = \"lfdem\"\n", "old"));
  const auto line = oldLfdem.find("slip_bound = ");
  ASSERT_NE(line, std::string::npos);
  oldLfdem.erase(line, oldLfdem.find('\n', line) + 1 - line);
  const Params lf = parseParams("[physics]\nconventions = \"lfdem\"\n", "now");
  EXPECT_EQ(lf.integrator.slip_bound, choice::SlipBound::Sliding);
  EXPECT_EQ(continuedParams(lf, parseResolvedInput(oldLfdem, "c.h5")).integrator.slip_bound,
            choice::SlipBound::Friction);
  // Params built in code name every key: nothing is taken.
  Params inCode;
  inCode.physics.mu_s = 1;
  EXPECT_EQ(toToml(continuedParams(inCode, run)), toToml(inCode));
}

TEST(Params, AResolvedInputWithoutAKeyRanAsTheCodeOfItsTime) {
  // A checkpoint written before integrator.error_model existed ran "smooth" (today's default
  // is "cones"), one before integrator.spring_onset or spring_release "free" (today's:
  // "bounded"); a key whose default never changed takes today's default.
  std::string text = toToml(Params{});
  for (const char* key : {"error_model = ", "spring_onset = ", "spring_release = "}) {
    const auto line = text.find(key);
    ASSERT_NE(line, std::string::npos) << key;
    text.erase(line, text.find('\n', line) + 1 - line);
  }
  EXPECT_EQ(Params{}.integrator.error_model, choice::ErrorModel::Cones);
  EXPECT_EQ(Params{}.integrator.spring_onset, choice::SpringOnset::Touches);
  EXPECT_EQ(Params{}.integrator.spring_release, choice::SpringRelease::Bounded);
  const Params old = parseResolvedInput(text, "c.h5");
  EXPECT_EQ(old.integrator.error_model, choice::ErrorModel::Smooth);
  EXPECT_EQ(old.integrator.spring_onset, choice::SpringOnset::Free);
  EXPECT_EQ(old.integrator.spring_release, choice::SpringRelease::Free);
  EXPECT_TRUE(old.defaulted.empty());
  Params expected;
  expected.integrator.error_model = choice::ErrorModel::Smooth;
  expected.integrator.spring_onset = choice::SpringOnset::Free;
  expected.integrator.spring_release = choice::SpringRelease::Free;
  EXPECT_EQ(toToml(old), toToml(expected));
}

TEST(Params, EveryKeyIsDescribed) {
  const std::string help = describeKeys();
  for (const auto& k : knownKeys()) EXPECT_NE(help.find(k), std::string::npos) << k;
}

TEST(Params, EveryChoiceRoundTripsThroughItsWord) {
  // Each word of a choice key sets its own enum value: read back, written to TOML and parsed
  // again, it is the same word; and no two words of a key coincide.
  int words = 0;
  for (const auto& k : shearjam::keys::keySpecs()) {
    std::set<std::string> seen;
    for (const auto& c : k.choices) {
      EXPECT_TRUE(seen.insert(c.name).second) << k.full() << ": " << c.name << " twice";
      EXPECT_FALSE(c.help.empty()) << k.full() << " = " << c.name << " has no help";
      Params p;
      applyOverride(p, k.full() + "=" + c.name);
      EXPECT_EQ(k.getWord(p), c.name) << k.full();
      // (Not parsed back: some words need a partner key, which validate() asks for.)
      EXPECT_NE(toToml(p).find(k.name + " = '" + c.name + "'"), std::string::npos) << k.full();
      ++words;
    }
  }
  EXPECT_GE(words, 40);  // 18 choice keys, 2 to 5 words each
}

TEST(Params, ShippedInputsAreValid) {
  namespace fs = std::filesystem;
  int count = 0;
  for (const auto& entry :
       fs::recursive_directory_iterator(fs::path(SHEARJAM_SOURCE_DIR) / "inputs")) {
    if (entry.path().extension() != ".toml") continue;
    // Sweep files (they name a base input) are checked point by point.
    std::ifstream in(entry.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const bool sweep = text.rfind("base = ", 0) == 0 || text.find("\nbase = ") != std::string::npos;
    if (sweep)
      EXPECT_NO_THROW(readSweep(entry.path().string())) << entry.path();
    else
      EXPECT_NO_THROW(loadParams(entry.path().string())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 15);
}

// --- the command-line contract: exit status and one-line errors ---------------------------------
using test::Outcome;
using test::shell;

TEST(Cli, VersionNamesKokkosAndSpaces) {
  const Outcome r = shell("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("shearjam "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Kokkos "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("execution spaces:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("host threads:"), std::string::npos) << r.output;
}

TEST(Cli, HelpListsCommandsAndKeys) {
  const Outcome r = shell("--help");
  EXPECT_EQ(r.status, 0);
  for (const char* word : {"run", "init", "sweep", "physics.mu_s", "--version"})
    EXPECT_NE(r.output.find(word), std::string::npos) << word;
}

TEST(Cli, BadInputExitsNonZeroWithOneLine) {
  const auto dir = test::scratchDir("cli_test");
  const auto input = dir / "bad.toml";
  std::ofstream(input) << "[system]\nphi = 2\n";
  const Outcome r = shell("run " + input.string() + " --out " + (dir / "out").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("error: " + input.string() + ": system.phi = 2"), std::string::npos)
      << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out")) << "bad input must not create output";
}
