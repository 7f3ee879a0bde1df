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

namespace shearjam {
namespace {

enum class Kind { Integer, Real, Word };

/// An allowed numeric interval; open ends exclude the bound.
struct Range {
  double lo, hi;
  bool loOpen = false, hiOpen = false;
  bool contains(double v) const {
    return (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi);
  }
  std::string text() const {
    auto num = [](double x) { return std::isinf(x) ? std::string("inf") : fmt::format("{:g}", x); };
    return fmt::format("{}{}, {}{}", loOpen ? '(' : '[', num(lo), num(hi), hiOpen ? ')' : ']');
  }
};

/// One input key: where it lives, what it accepts, how to read and write it in Params.
struct KeySpec {
  std::string section, name;
  Kind kind;
  Range range{0, 0};
  std::vector<std::pair<std::string, double>> words;  // Real: words standing for values
  std::vector<std::string> choices;                   // Word: allowed values
  std::string doc;
  std::function<void(Params&, double)> setNumber;
  std::function<double(const Params&)> getNumber;
  std::function<void(Params&, const std::string&)> setWord;
  std::function<std::string(const Params&)> getWord;

  std::string full() const { return section + "." + name; }

  std::string allowed() const {
    if (kind == Kind::Word) {
      if (choices.empty()) return "a string";
      std::string s = "one of";
      for (const auto& c : choices) s += " \"" + c + "\"";
      return s;
    }
    std::string s =
        fmt::format("{} in {}", kind == Kind::Integer ? "an integer" : "a number", range.text());
    for (const auto& w : words) s += " or \"" + w.first + "\"";
    return s;
  }
};

template <class S, class T>
KeySpec numberKey(S Params::*sec, T S::*member, std::string section, std::string name, Range range,
                  std::string doc, std::vector<std::pair<std::string, double>> words = {}) {
  KeySpec k;
  k.section = std::move(section);
  k.name = std::move(name);
  k.kind = std::is_integral<T>::value ? Kind::Integer : Kind::Real;
  k.range = range;
  k.words = std::move(words);
  k.doc = std::move(doc);
  k.setNumber = [sec, member](Params& p, double v) { (p.*sec).*member = static_cast<T>(v); };
  k.getNumber = [sec, member](const Params& p) { return static_cast<double>((p.*sec).*member); };
  return k;
}

template <class S>
KeySpec wordKey(S Params::*sec, std::string S::*member, std::string section, std::string name,
                std::vector<std::string> choices, std::string doc) {
  KeySpec k;
  k.section = std::move(section);
  k.name = std::move(name);
  k.kind = Kind::Word;
  k.choices = std::move(choices);
  k.doc = std::move(doc);
  k.setWord = [sec, member](Params& p, const std::string& v) { (p.*sec).*member = v; };
  k.getWord = [sec, member](const Params& p) { return (p.*sec).*member; };
  return k;
}

const std::vector<KeySpec>& keySpecs() {
  using P = Params;
  const double inf = kInfinity;
  static const std::vector<KeySpec> specs = {
      numberKey(&P::system, &P::System::N, "system", "N", {2, 1e8}, "number of particles"),
      numberKey(&P::system, &P::System::phi, "system", "phi", {0, 0.74, true, true},
                "solid volume fraction"),
      numberKey(&P::system, &P::System::size_ratio, "system", "size_ratio", {1, 10},
                "large/small radius"),
      numberKey(&P::system, &P::System::small_volume_fraction, "system", "small_volume_fraction",
                {0, 1}, "share of the solid volume in small particles"),
      numberKey(&P::system, &P::System::seed, "system", "seed", {0, 9.0e15},
                "random seed of the initial configuration"),
      wordKey(&P::system, &P::System::configuration, "system", "configuration", {},
              "start from this file (our checkpoint.h5 or LF_DEM text); \"\" = generate"),

      numberKey(&P::physics, &P::Physics::mu_s, "physics", "mu_s", {0, inf},
                "sliding friction coefficient", {{"inf", inf}}),
      numberKey(&P::physics, &P::Physics::mu_r, "physics", "mu_r", {0, inf},
                "rolling friction coefficient", {{"inf", inf}}),
      numberKey(&P::physics, &P::Physics::F0, "physics", "F0", {0, 1e12},
                "repulsion amplitude [F0]; 0 = none (rate control only)"),
      numberKey(&P::physics, &P::Physics::debye_length, "physics", "debye_length",
                {0, 10, true, false}, "repulsion screening length lambda [a]"),
      numberKey(&P::physics, &P::Physics::kn, "physics", "kn", {0, 1e15, true, false},
                "normal contact stiffness [force unit/a]", {{"auto", 0.0}}),
      numberKey(&P::physics, &P::Physics::kt_ratio, "physics", "kt_ratio", {0, 100},
                "sliding stiffness k_t/k_n"),
      numberKey(&P::physics, &P::Physics::kr_ratio, "physics", "kr_ratio", {0, 100},
                "rolling stiffness k_r/k_n"),
      numberKey(&P::physics, &P::Physics::lub_cutoff, "physics", "lub_cutoff", {0, 10, true, false},
                "lubrication range xi_max of 2h/(a_i+a_j)"),
      numberKey(&P::physics, &P::Physics::lub_regularization, "physics", "lub_regularization",
                {0, 1, true, true}, "lubrication regularization delta"),
      wordKey(&P::physics, &P::Physics::repulsion_scaling, "physics", "repulsion_scaling",
              {"plain", "derjaguin", "lfdem"},
              "repulsion amplitude: plain F0; derjaguin F0 a_ij/a, a_ij = 2 a_i a_j/(a_i+a_j); "
              "lfdem F0 a_i a_j/((a_i+a_j) a), LF_DEM's (F0/2 between two radius-a spheres)"),
      wordKey(&P::physics, &P::Physics::stresslet, "physics", "stresslet", {"dipole", "resistance"},
              "lubrication stresslet: dipole -sym(r_ij (x) F_lub), lever a_i+a_j+h; resistance "
              "Jeffrey's X^G..Y^M 1/xi and log terms, lever a_i+a_j (LF_DEM's route)"),
      wordKey(&P::physics, &P::Physics::conventions, "physics", "conventions",
              {"shearjam", "lfdem"},
              "model conventions: shearjam (the complete model) or lfdem (LF_DEM's); sets the "
              "defaults of one_body_stresslet, squeeze_log_term, stresslet_lever, stresslet, "
              "spring_scaling, rolling_lever and repulsion_scaling (given keys win)"),
      wordKey(&P::physics, &P::Physics::one_body_stresslet, "physics", "one_body_stresslet",
              {"einstein", "none"},
              "each sphere's own stresslet (20/3) pi eta a^3 E_inf (+2.5 phi in eta_r), or none "
              "(LF_DEM)"),
      wordKey(&P::physics, &P::Physics::squeeze_log_term, "physics", "squeeze_log_term",
              {"included", "dropped"},
              "the log(1/xi) term of the squeeze resistance X^A (and so of X^G, X^M): included "
              "(Jeffrey-Onishi), or dropped (LF_DEM: 1/xi alone)"),
      wordKey(&P::physics, &P::Physics::stresslet_lever, "physics", "stresslet_lever",
              {"separation", "contact"},
              "lever of the E_inf forcing and the lubrication stresslet: separation |r_ij|, or "
              "contact a_i+a_j (LF_DEM: Jeffrey's G, H, M; needs stresslet = resistance)"),
      wordKey(&P::physics, &P::Physics::spring_scaling, "physics", "spring_scaling",
              {"none", "mean_radius"},
              "contact springs k_n, k_t, k_r per pair: none, or times (a_i+a_j)/(2a) (LF_DEM)"),
      wordKey(&P::physics, &P::Physics::rolling_lever, "physics", "rolling_lever",
              {"reduced", "radii"},
              "rolling couple: reduced a_ij n x F_r on i and -a_ij n x F_r on j, or radii a_i "
              "and -a_j (LF_DEM)"),
      numberKey(&P::physics, &P::Physics::critical_load, "physics", "critical_load", {0, 1e12},
                "critical-load friction: only beyond F_CL [force unit], cap mu(F_n - F_CL); "
                "0 = friction in every contact (the paper)"),
      numberKey(&P::physics, &P::Physics::overlap_target, "physics", "overlap_target",
                {0, 0.5, true, false}, "largest overlap/a that kn = \"auto\" holds"),
      wordKey(&P::physics, &P::Physics::kn_softening, "physics", "kn_softening",
              {"always", "transient"},
              "when kn = \"auto\" may soften: always, or only during run.transient_strain "
              "(then it only stiffens)"),

      wordKey(&P::shear, &P::Shear::control, "shear", "control", {"stress", "rate"},
              "imposed shear stress or imposed shear rate"),
      numberKey(&P::shear, &P::Shear::stress, "shear", "stress", {0, 1e12, true, false},
                "imposed shear stress [sigma0]"),
      numberKey(&P::shear, &P::Shear::rate, "shear", "rate", {0, 1e12, true, false},
                "imposed shear rate [gammadot0]"),

      numberKey(
          &P::shear, &P::Shear::jam_viscosity, "shear", "jam_viscosity", {1, 1e15},
          "stop as shear-jammed when eta_r exceeds this over an output interval (either control)"),

      numberKey(&P::units, &P::Units::force_nN, "units", "force_nN", {0, 1e12},
                "F0 in nN, to report sigma in Pa and gammadot in 1/s; 0 = not given"),
      numberKey(&P::units, &P::Units::radius_um, "units", "radius_um", {0, 1e6},
                "small radius a in micrometres; 0 = not given"),
      numberKey(&P::units, &P::Units::viscosity_Pas, "units", "viscosity_Pas", {0, 1e9},
                "solvent viscosity eta0 in Pa s; 0 = not given"),

      numberKey(&P::run, &P::Run::strain, "run", "strain", {0, 1e9, true, false}, "total strain"),
      numberKey(&P::run, &P::Run::transient_strain, "run", "transient_strain", {0, 1e9},
                "strain excluded from averages; auto = the start that maximizes the "
                "uncorrelated samples after it (at most half the run)",
                {{"auto", -1.0}}),
      numberKey(&P::run, &P::Run::output_strain, "run", "output_strain", {0, 1e9, true, false},
                "strain between time-series rows and frames"),
      numberKey(&P::run, &P::Run::checkpoint_strain, "run", "checkpoint_strain",
                {0, 1e9, true, false}, "strain between checkpoints"),
      numberKey(&P::run, &P::Run::strain_max, "run", "strain_max", {0, 1e9},
                "a run not steady at run.strain goes on, checking at each checkpoint, until it "
                "is or reaches this strain; 0 = stop at run.strain"),
      numberKey(&P::run, &P::Run::rattler_threshold, "run", "rattler_threshold", {0, 12},
                "contacts a particle needs to count in Z; 0 = auto (4 frictionless, 2 frictional)"),
      numberKey(&P::run, &P::Run::overlap_abort, "run", "overlap_abort", {0, 2, true, false},
                "stop with a diagnostic when an overlap exceeds this [a]"),

      wordKey(&P::integrator, &P::Integrator::method, "integrator", "method",
              {"euler", "midpoint", "rkc"}, "time stepping scheme"),
      numberKey(&P::integrator, &P::Integrator::stages, "integrator", "stages", {2, 64},
                "method = \"rkc\": stages (solves) per step; stable for |lambda dt| up to "
                "~0.65 stages^2; auto = the fewest that hold the step's dt times an estimate "
                "of the stiffest rate (at most 20)",
                {{"auto", 0.0}}),
      numberKey(&P::integrator, &P::Integrator::disp_max, "integrator", "disp_max",
                {0, 0.1, true, false},
                "largest non-affine displacement per step [a] (step = \"error\": its bound; "
                "step = \"displacement\": 0.001 unless given)"),
      wordKey(&P::integrator, &P::Integrator::step, "integrator", "step", {"displacement", "error"},
              "step size: displacement (disp_max over the largest speed or contact slip) or "
              "error (the Euler-midpoint difference held below integrator.tolerance); unless "
              "given, the method's: error for rkc, displacement for euler and midpoint (and "
              "displacement alone means euler)"),
      numberKey(&P::integrator, &P::Integrator::tolerance, "integrator", "tolerance",
                {0, 0.1, true, false},
                "step = \"error\": largest local error of a step, on positions and contact "
                "springs [a]"),

      numberKey(&P::solver, &P::Solver::tolerance, "solver", "tolerance", {0, 1e-2, true, false},
                "PCG relative residual (stress control: of the combined velocities, shared "
                "by the two right-hand sides)"),
      numberKey(&P::solver, &P::Solver::max_iterations, "solver", "max_iterations", {1, 1e7},
                "PCG iteration cap"),
      wordKey(&P::solver, &P::Solver::preconditioner, "solver", "preconditioner",
              {"auto", "block_jacobi", "sgs", "dilu"},
              "PCG preconditioner (auto: the one perf/NOTES.md measured best on this backend)"),
      wordKey(&P::solver, &P::Solver::sweep_order, "solver", "sweep_order",
              {"auto", "colors", "domains", "pipeline"},
              "sgs/dilu order (auto: the one columns asks for on host backends, colors on "
              "GPUs; domains: one per thread, then a colored interface; pipeline: one per "
              "thread, swept at once, each row waiting for its partners in the others)"),
      wordKey(&P::solver, &P::Solver::columns, "solver", "columns",
              {"auto", "fused", "sequential", "threads", "team"},
              "split PCG right-hand sides: fused (all in every kernel), sequential (one after "
              "the other), threads (one per host thread, each swept over one domain, no "
              "launches, whatever sweep_order says), team (every host thread on each in turn, "
              "one pipelined domain each, one launch per solve, whatever sweep_order says); "
              "auto: threads on one thread or below 2000 particles per thread, else team, on "
              "host backends; fused on GPUs and with an explicit sweep_order"),
      wordKey(&P::solver, &P::Solver::pcg, "solver", "pcg", {"auto", "eisenstat", "plain"},
              "sgs/dilu PCG form (auto, eisenstat: Eisenstat's trick, no operator pass per "
              "iteration; plain: textbook PCG)"),
      wordKey(&P::solver, &P::Solver::warm_start, "solver", "warm_start",
              {"extrapolate", "previous"},
              "PCG initial guess: the line through the last two solutions, or the last one"),
      numberKey(&P::solver, &P::Solver::refactor_interval, "solver", "refactor_interval", {1, 1e6},
                "sgs/dilu: steps between factorizations of the pivots (also at each new sweep "
                "order); the solves between keep them"),

      numberKey(&P::neighbor, &P::Neighbor::skin, "neighbor", "skin", {0, 10, true, false},
                "Verlet skin [a]"),
  };
  return specs;
}

const KeySpec* findKey(const std::string& full) {
  for (const auto& k : keySpecs())
    if (k.full() == full) return &k;
  return nullptr;
}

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
    if (!k.choices.empty() && std::find(k.choices.begin(), k.choices.end(), v) == k.choices.end())
      throw bad("not an allowed value");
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
  if (given("method") && !given("step")) in.step = in.method == "rkc" ? "error" : "displacement";
  if (given("step") && !given("method") && !in.errorControlled()) in.method = "euler";
  if (!in.errorControlled() && !given("disp_max"))
    in.disp_max = Params::Integrator::kDisplacementRuleMax;
}

/// physics.conventions sets the convention keys an input leaves out (given keys win); LF_DEM's
/// contact-lever stresslet is the resistance route.
void completeConventions(Params& p, const std::function<bool(const std::string&)>& given) {
  Params::Physics& ph = p.physics;
  const bool lfdem = ph.conventions == "lfdem";
  auto preset = [&](const char* key, std::string& value, const char* shearjam, const char* lf) {
    if (!given(key)) value = lfdem ? lf : shearjam;
  };
  preset("one_body_stresslet", ph.one_body_stresslet, "einstein", "none");
  preset("squeeze_log_term", ph.squeeze_log_term, "included", "dropped");
  preset("stresslet_lever", ph.stresslet_lever, "separation", "contact");
  preset("spring_scaling", ph.spring_scaling, "none", "mean_radius");
  preset("rolling_lever", ph.rolling_lever, "reduced", "radii");
  preset("repulsion_scaling", ph.repulsion_scaling, "plain", "lfdem");
  if (!given("stresslet") && ph.stresslet_lever == "contact") ph.stresslet = "resistance";
}

void validate(const Params& p, const std::string& origin) {
  auto fail = [&](const std::string& what) {
    return InputError(fmt::format("{}: {}", origin, what));
  };
  if (p.physics.F0 == 0 && p.shear.stressControlled())
    throw fail("physics.F0 = 0 needs shear.control = \"rate\" (the stress unit F0/6pi a^2 is 0)");
  if (p.physics.stresslet_lever == "contact" && p.physics.stresslet != "resistance")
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
  if (p.integrator.method == "rkc" && !p.integrator.errorControlled())
    throw fail(
        "integrator.method = \"rkc\" needs integrator.step = \"error\" (its long steps are "
        "held by the error estimate, not by disp_max)");
  if (p.integrator.errorControlled() && p.integrator.method == "euler")
    throw fail(
        "integrator.step = \"error\" needs integrator.method = \"midpoint\" or \"rkc\" (the "
        "error is the difference between an Euler step and the method's)");
  if (p.physics.kn_softening == "transient" && p.run.transientAuto())
    throw fail(
        "physics.kn_softening = \"transient\" needs a numeric run.transient_strain (with "
        "\"auto\" the transient is known only after the run)");
  if (p.run.overlap_abort <= p.physics.overlap_target)
    throw fail(fmt::format("run.overlap_abort = {:g} must exceed physics.overlap_target = {:g}",
                           p.run.overlap_abort, p.physics.overlap_target));
}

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
  auto givenIn = [&](const std::string& section) {
    return [&root, &overrides, section](const std::string& key) {
      const std::string full = section + "." + key;
      return root.at_path(full).node() != nullptr ||
             std::any_of(overrides.begin(), overrides.end(),
                         [&](const std::string& o) { return o.rfind(full + "=", 0) == 0; });
    };
  };
  completeIntegrator(p, givenIn("integrator"));
  completeConventions(p, givenIn("physics"));
  validate(p, overrides.empty() ? origin : origin + " (with --set overrides)");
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
  }
  return out;
}

}  // namespace shearjam
