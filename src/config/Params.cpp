// SPDX-License-Identifier: BSD-3-Clause
#include "config/Params.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "config/KeyTable.hpp"

namespace shearjam {
namespace {

using keys::findKey;
using keys::KeySpec;
using keys::keySpecs;
using keys::Kind;

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(a[i - 1]) == std::tolower(b[j - 1]);
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string unknownKeyMessage(const std::string& origin, const std::string& full) {
  std::string best;
  std::size_t bestDist = std::string::npos;
  for (const auto& k : keySpecs()) {
    const std::size_t d = editDistance(full, k.full());
    if (d < bestDist) bestDist = d, best = k.full();
  }
  std::string msg = fmt::format("{}: unknown key '{}'", origin, full);
  if (bestDist <= std::max<std::size_t>(3, full.size() / 3))
    msg += fmt::format(" (did you mean '{}'?)", best);
  return msg;
}

std::string describeNode(const toml::node& node) {
  std::ostringstream os;
  if (node.is_string())
    os << '"' << node.as_string()->get() << '"';
  else if (node.is_floating_point())
    os << fmt::format("{}", node.as_floating_point()->get());  // shortest round-trip form
  else if (node.is_value())
    node.visit([&](auto&& v) { os << v; });
  else
    os << (node.is_table() ? "a table" : "an array");
  return os.str();
}

void assign(Params& p, const KeySpec& k, const toml::node& node, const std::string& origin) {
  auto bad = [&](const char* why) {
    return InputError(fmt::format("{}: {} = {}: {}; allowed: {}", origin, k.full(),
                                  describeNode(node), why, k.allowed()));
  };
  if (k.kind == Kind::Word) {
    if (!node.is_string()) throw bad("expected a string");
    const std::string v = node.as_string()->get();
    if (!k.allows(v)) throw bad("not an allowed value");
    k.setWord(p, v);
    return;
  }
  double v = 0;
  if (node.is_string()) {
    const std::string w = node.as_string()->get();
    auto it = std::find_if(k.words.begin(), k.words.end(), [&](auto& e) { return e.first == w; });
    if (it == k.words.end()) throw bad("expected a number");
    k.setNumber(p, it->second);
    return;
  } else if (node.is_integer()) {
    v = static_cast<double>(node.as_integer()->get());
  } else if (node.is_floating_point()) {
    if (k.kind == Kind::Integer) throw bad("expected an integer");
    v = node.as_floating_point()->get();
  } else {
    throw bad("expected a number");
  }
  if (std::isnan(v) || !k.range.contains(v)) throw bad("out of range");
  k.setNumber(p, v);
}

void applyTable(Params& p, const toml::table& root, const std::string& origin) {
  for (const auto& [section, node] : root) {
    const std::string sec(section.str());
    const toml::table* tbl = node.as_table();
    if (!tbl) {
      const bool known = std::any_of(keySpecs().begin(), keySpecs().end(),
                                     [&](const KeySpec& k) { return k.section == sec; });
      throw InputError(known ? fmt::format("{}: '{}' must be a [{}] table", origin, sec, sec)
                             : unknownKeyMessage(origin, sec));
    }
    for (const auto& [key, value] : *tbl) {
      const std::string full = sec + "." + std::string(key.str());
      const KeySpec* k = findKey(full);
      if (!k) throw InputError(unknownKeyMessage(origin, full));
      assign(p, *k, value, origin);
    }
  }
}

toml::table toTable(const Params& p) {
  toml::table root;
  for (const auto& k : keySpecs()) {
    if (!root.contains(k.section)) root.insert(k.section, toml::table{});
    toml::table& sec = *root[k.section].as_table();
    if (k.kind == Kind::Word) {
      sec.insert(k.name, k.getWord(p));
      continue;
    }
    const double v = k.getNumber(p);
    auto word =
        std::find_if(k.words.begin(), k.words.end(), [&](auto& e) { return e.second == v; });
    if (word != k.words.end())
      sec.insert(k.name, word->first);
    else if (k.kind == Kind::Integer)
      sec.insert(k.name, static_cast<std::int64_t>(v));
    else
      sec.insert(k.name, v);
  }
  return root;
}

}  // namespace

void applyOverride(Params& p, const std::string& assignment) {
  const std::string origin = fmt::format("--set {}", assignment);
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("{}: expected section.key=value", origin));
  const std::string full = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  const KeySpec* k = findKey(full);
  if (!k) throw InputError(unknownKeyMessage(origin, full));
  // The value in TOML syntax (numbers, inf, "quoted"); anything else is taken as a bare word.
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};
  }
  assign(p, *k, *parsed.get("v"), origin);
}

/// The integrator keys an input leaves out follow those it gives, so that an input written
/// before the defaults became rkc's keeps its behaviour: a method's step rule is its own
/// (rkc needs "error"; Euler and midpoint ran with "displacement"), a "displacement" rule
/// alone is Euler's, and that rule's disp_max is its own default.
void completeIntegrator(Params& p, const std::function<bool(const std::string&)>& given) {
  Params::Integrator& in = p.integrator;
  using choice::Method;
  using choice::StepRule;
  if (given("integrator.method") && !given("integrator.step"))
    in.step = in.method == Method::Rkc ? StepRule::Error : StepRule::Displacement;
  if (given("integrator.step") && !given("integrator.method") && !in.errorControlled())
    in.method = Method::Euler;
  if (!in.errorControlled() && !given("integrator.disp_max"))
    in.disp_max = Params::Integrator::kDisplacementRuleMax;
}

/// physics.conventions sets the convention keys an input leaves out (given keys win); LF_DEM's
/// contact-lever stresslet is the resistance route.
void completeConventions(Params& p, const std::function<bool(const std::string&)>& given) {
  Params::Physics& ph = p.physics;
  using namespace choice;
  const bool lfdem = ph.conventions == Conventions::Lfdem;
  auto preset = [&](const char* key, auto& value, auto shearjam, auto lf) {
    if (!given(key)) value = lfdem ? lf : shearjam;
  };
  preset("physics.one_body_stresslet", ph.one_body_stresslet, OneBodyStresslet::Einstein,
         OneBodyStresslet::None);
  preset("physics.squeeze_log_term", ph.squeeze_log_term, SqueezeLogTerm::Included,
         SqueezeLogTerm::Dropped);
  preset("physics.stresslet_lever", ph.stresslet_lever, StressletLever::Separation,
         StressletLever::Contact);
  preset("physics.spring_scaling", ph.spring_scaling, SpringScaling::None,
         SpringScaling::MeanRadius);
  preset("physics.rolling_lever", ph.rolling_lever, RollingLever::Reduced, RollingLever::Radii);
  preset("physics.spring_turning", ph.spring_turning, SpringTurning::Rotate,
         SpringTurning::Project);
  preset("physics.repulsion_scaling", ph.repulsion_scaling, RepulsionScaling::Plain,
         RepulsionScaling::Lfdem);
  preset("integrator.slip_bound", p.integrator.slip_bound, SlipBound::Friction, SlipBound::Sliding);
  // LF_DEM's slip source belongs to its displacement rule (error control takes none).
  preset("integrator.slip_source", p.integrator.slip_source, SlipSource::Start,
         p.integrator.errorControlled() ? SlipSource::Start : SlipSource::LastStep);
  // ... and its corrector's contacts to a scheme with a stage (Euler has none).
  preset("integrator.stage_contacts", p.integrator.stage_contacts, StageContacts::Start,
         p.integrator.errorControlled() || p.integrator.method == Method::Euler
             ? StageContacts::Start
             : StageContacts::Stage);
  if (!given("physics.stresslet") && ph.stresslet_lever == StressletLever::Contact)
    ph.stresslet = Stresslet::Resistance;
}

void presetConventions(Params& p) {
  completeConventions(p, [](const std::string&) { return false; });
}

void validate(const Params& p, const std::string& origin) {
  using namespace choice;
  auto fail = [&](const std::string& what) {
    return InputError(fmt::format("{}: {}", origin, what));
  };
  if (p.physics.F0 == 0 && p.shear.stressControlled())
    throw fail("physics.F0 = 0 needs shear.control = \"rate\" (the stress unit F0/6pi a^2 is 0)");
  if (p.physics.stresslet_lever == StressletLever::Contact &&
      p.physics.stresslet != Stresslet::Resistance)
    throw fail(
        "physics.stresslet_lever = \"contact\" needs physics.stresslet = \"resistance\" (the "
        "contact-lever stresslet is Jeffrey's G, H, M; the dipole's lever is |r_ij|)");
  if (p.physics.mu_r > 0 && p.physics.kr_ratio == 0)
    throw fail("physics.mu_r > 0 needs physics.kr_ratio in (0, 100] (no rolling spring)");
  if (p.physics.mu_s > 0 && p.physics.kt_ratio == 0)
    throw fail("physics.mu_s > 0 needs physics.kt_ratio in (0, 100] (no sliding spring)");
  if (p.run.transient_strain >= p.run.strain)
    throw fail(fmt::format("run.transient_strain = {:g} must be < run.strain = {:g}",
                           p.run.transient_strain, p.run.strain));
  if (p.run.strain_max != 0 && p.run.strain_max < p.run.strain)
    throw fail(fmt::format("run.strain_max = {:g} must be 0 (off) or >= run.strain = {:g}",
                           p.run.strain_max, p.run.strain));
  if (p.run.output_strain > p.run.strain)
    throw fail(fmt::format("run.output_strain = {:g} must be <= run.strain = {:g}",
                           p.run.output_strain, p.run.strain));
  if (p.integrator.method == Method::Rkc && !p.integrator.errorControlled())
    throw fail(
        "integrator.method = \"rkc\" needs integrator.step = \"error\" (its long steps are "
        "held by the error estimate, not by disp_max)");
  if (p.integrator.errorControlled() && p.integrator.method == Method::Euler)
    throw fail(
        "integrator.step = \"error\" needs integrator.method = \"midpoint\" or \"rkc\" (the "
        "error is the difference between an Euler step and the method's)");
  if (p.integrator.slip_source == SlipSource::LastStep && p.integrator.errorControlled())
    throw fail(
        "integrator.slip_source = \"last_step\" needs integrator.step = \"displacement\" (the "
        "error-controlled step takes no slip bound from past velocities)");
  if (p.integrator.stage_contacts != StageContacts::Start && p.integrator.method == Method::Euler)
    throw fail(
        "integrator.stage_contacts = \"stage\" or \"stage_breaks\" needs a method with stages "
        "(midpoint, heun or rkc; euler evaluates only the step's start)");
  if (p.physics.kn_softening == KnSoftening::Transient && p.run.transientAuto())
    throw fail(
        "physics.kn_softening = \"transient\" needs a numeric run.transient_strain (with "
        "\"auto\" the transient is known only after the run)");
  if (p.run.overlap_abort <= p.physics.overlap_target)
    throw fail(fmt::format("run.overlap_abort = {:g} must exceed physics.overlap_target = {:g}",
                           p.run.overlap_abort, p.physics.overlap_target));
}

namespace {
/// Keys whose value, left out, is not what the code did before the key existed (a default
/// changed, or other keys now imply another), with that value: a resolved input without the key
/// was written by a code that ran that way.
const std::pair<const char*, const char*> kBeforeTheKey[] = {
    {"integrator.error_model", "smooth"},    // default "cones" since session 30 (issue 34)
    {"integrator.spring_onset", "free"},     // default "bounded" since session 32 (issue 34)
    {"integrator.spring_release", "free"},   // default "bounded" since session 33 (issue 34)
    {"integrator.slip_bound", "friction"},   // conventions = "lfdem" sets "sliding" (issue 31)
    {"integrator.slip_source", "start"},     // ... and "last_step" (displacement rule, session 36)
    {"integrator.stage_contacts", "start"},  // ... and "stage" (heun, midpoint; session 36)
    {"physics.spring_turning", "rotate"},    // conventions = "lfdem" sets "project" (issue 31)
};

void copyKey(const KeySpec& k, const Params& from, Params& to) {
  if (k.kind == Kind::Word)
    k.setWord(to, k.getWord(from));
  else
    k.setNumber(to, k.getNumber(from));
}

std::string valueText(const KeySpec& k, const Params& p) {
  return k.kind == Kind::Word ? fmt::format("\"{}\"", k.getWord(p))
                              : fmt::format("{}", k.getNumber(p));
}
}  // namespace

Params parseParams(const std::string& text, const std::string& origin,
                   const std::vector<std::string>& overrides) {
  Params p;
  toml::table root;
  try {
    root = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", origin, where.line,
                                 where.column, e.description()));
  }
  applyTable(p, root, origin);
  for (const auto& o : overrides) applyOverride(p, o);
  auto given = [&](const std::string& full) {
    return root.at_path(full).node() != nullptr ||
           std::any_of(overrides.begin(), overrides.end(),
                       [&](const std::string& o) { return o.rfind(full + "=", 0) == 0; });
  };
  completeIntegrator(p, given);
  completeConventions(p, given);
  validate(p, overrides.empty() ? origin : origin + " (with --set overrides)");
  for (const auto& k : keySpecs())
    if (!given(k.full())) p.defaulted[k.full()] = valueText(k, p);
  return p;
}

Params parseResolvedInput(const std::string& text, const std::string& origin) {
  Params p = parseParams(text, origin);
  for (const auto& [key, before] : kBeforeTheKey)
    if (p.defaulted.count(key)) applyOverride(p, fmt::format("{}={}", key, before));
  p.defaulted.clear();  // a resolved input names every key
  return p;
}

Params continuedParams(const Params& requested, const Params& checkpointRun,
                       std::vector<std::string>* kept) {
  Params p = requested;
  for (const auto& [full, parsed] : requested.defaulted) {
    const KeySpec* k = findKey(full);
    if (!k || full == "run.strain" || full == "run.strain_max" || full == "run.checkpoint_strain")
      continue;
    // Left out but set since in code: what it holds now is meant.
    if (valueText(*k, requested) != parsed) continue;
    copyKey(*k, checkpointRun, p);
    if (kept && valueText(*k, p) != valueText(*k, requested))
      kept->push_back(fmt::format("{} = {}", full, valueText(*k, p)));
  }
  return p;
}

Params loadParams(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the input file", path));
  std::stringstream text;
  text << in.rdbuf();
  Params p = parseParams(text.str(), path, overrides);
  // A configuration path is relative to the input file, like every path in an input.
  namespace fs = std::filesystem;
  if (!p.system.configuration.empty() && fs::path(p.system.configuration).is_relative())
    p.system.configuration =
        (fs::path(path).parent_path() / p.system.configuration).lexically_normal().string();
  return p;
}

std::string toToml(const Params& p) {
  std::ostringstream os;
  os << toTable(p) << '\n';
  return os.str();
}

std::string toJson(const Params& p) {
  std::ostringstream os;
  os << toml::json_formatter{toTable(p)};
  return os.str();
}

std::vector<std::string> knownKeys() {
  std::vector<std::string> keys;
  for (const auto& k : keySpecs()) keys.push_back(k.full());
  return keys;
}

std::string describeKeys() {
  const Params defaults;
  const toml::table table = toTable(defaults);
  std::string out;
  for (const auto& k : keySpecs()) {
    out += fmt::format("  {:<34} {:<10} {}; {}\n", k.full(),
                       describeNode(*table.at_path(k.full()).node()), k.doc, k.allowed());
    for (const auto& c : k.choices) out += fmt::format("{:<48}{}: {}\n", "", c.name, c.help);
  }
  return out;
}

}  // namespace shearjam
