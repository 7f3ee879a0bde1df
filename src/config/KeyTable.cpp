// SPDX-License-Identifier: BSD-3-Clause
#include "config/KeyTable.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <type_traits>

namespace shearjam::keys {
namespace {
/// What every key has: its place, kind and documentation.
KeySpec keyOf(std::string section, std::string name, Kind kind, std::string doc) {
  KeySpec k;
  k.section = std::move(section);
  k.name = std::move(name);
  k.kind = kind;
  k.doc = std::move(doc);
  return k;
}

template <class S, class T>
KeySpec numberKey(S Params::*sec, T S::*member, std::string section, std::string name, Range range,
                  std::string doc, std::vector<std::pair<std::string, double>> words = {}) {
  KeySpec k = keyOf(std::move(section), std::move(name),
                    std::is_integral<T>::value ? Kind::Integer : Kind::Real, std::move(doc));
  k.range = range;
  k.words = std::move(words);
  k.setNumber = [sec, member](Params& p, double v) { (p.*sec).*member = static_cast<T>(v); };
  k.getNumber = [sec, member](const Params& p) { return static_cast<double>((p.*sec).*member); };
  return k;
}

/// A key that takes any string.
template <class S>
KeySpec wordKey(S Params::*sec, std::string S::*member, std::string section, std::string name,
                std::string doc) {
  KeySpec k = keyOf(std::move(section), std::move(name), Kind::Word, std::move(doc));
  k.setWord = [sec, member](Params& p, const std::string& v) { (p.*sec).*member = v; };
  k.getWord = [sec, member](const Params& p) { return (p.*sec).*member; };
  return k;
}

/// A key whose words are the enum E's, from its table in config/Choices.hpp.
template <class S, class E>
KeySpec choiceKey(S Params::*sec, E S::*member, std::string section, std::string name,
                  std::string doc) {
  KeySpec k = keyOf(std::move(section), std::move(name), Kind::Word, std::move(doc));
  for (const auto& e : choice::Table<E>::entries) k.choices.push_back({e.name, e.help});
  k.setWord = [sec, member, full = k.full()](Params& p, const std::string& v) {
    const std::optional<E> e = choice::parse<E>(v);
    if (!e) throw InputError(fmt::format("{} = \"{}\": not one of its words", full, v));
    (p.*sec).*member = *e;
  };
  k.getWord = [sec, member](const Params& p) {
    return std::string(choice::name((p.*sec).*member));
  };
  return k;
}

}  // namespace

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
      wordKey(&P::system, &P::System::configuration, "system", "configuration",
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
      choiceKey(&P::physics, &P::Physics::repulsion_scaling, "physics", "repulsion_scaling",
                "repulsion amplitude"),
      choiceKey(&P::physics, &P::Physics::stresslet, "physics", "stresslet",
                "lubrication stresslet"),
      choiceKey(
          &P::physics, &P::Physics::conventions, "physics", "conventions",
          "model conventions; they set the defaults of one_body_stresslet, "
          "squeeze_log_term, stresslet_lever, stresslet, spring_scaling, rolling_lever, "
          "spring_turning, "
          "repulsion_scaling, integrator.slip_bound, slip_source and stage_contacts (given keys "
          "win)"),
      choiceKey(&P::physics, &P::Physics::one_body_stresslet, "physics", "one_body_stresslet",
                "each sphere's own stresslet"),
      choiceKey(&P::physics, &P::Physics::squeeze_log_term, "physics", "squeeze_log_term",
                "the log(1/xi) term of the squeeze resistance X^A (and so of X^G, X^M)"),
      choiceKey(&P::physics, &P::Physics::stresslet_lever, "physics", "stresslet_lever",
                "lever of the E_inf forcing and the lubrication stresslet"),
      choiceKey(&P::physics, &P::Physics::spring_scaling, "physics", "spring_scaling",
                "contact springs k_n, k_t, k_r per pair"),
      choiceKey(&P::physics, &P::Physics::spring_turning, "physics", "spring_turning",
                "how a contact's stretches follow its turning normal"),
      choiceKey(&P::physics, &P::Physics::rolling_lever, "physics", "rolling_lever",
                "lever of the rolling couple"),
      numberKey(&P::physics, &P::Physics::critical_load, "physics", "critical_load", {0, 1e12},
                "critical-load friction: only beyond F_CL [force unit], cap mu(F_n - F_CL); "
                "0 = friction in every contact (the paper)"),
      numberKey(&P::physics, &P::Physics::overlap_target, "physics", "overlap_target",
                {0, 0.5, true, false}, "largest overlap/a that kn = \"auto\" holds"),
      choiceKey(&P::physics, &P::Physics::kn_softening, "physics", "kn_softening",
                "when kn = \"auto\" may soften"),

      choiceKey(&P::shear, &P::Shear::control, "shear", "control", "what is imposed"),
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

      choiceKey(&P::integrator, &P::Integrator::method, "integrator", "method",
                "time stepping scheme"),
      numberKey(&P::integrator, &P::Integrator::stages, "integrator", "stages", {2, 64},
                "method = \"rkc\": stages (solves) per step; stable for |lambda dt| up to "
                "~0.65 stages^2; auto = the fewest that hold the step's dt times an estimate "
                "of the stiffest rate (at most 20)",
                {{"auto", 0.0}}),
      numberKey(&P::integrator, &P::Integrator::disp_max, "integrator", "disp_max",
                {0, 0.1, true, false},
                "largest non-affine displacement per step [a] (step = \"error\": its bound; "
                "step = \"displacement\": 0.001 unless given)"),
      choiceKey(&P::integrator, &P::Integrator::step, "integrator", "step",
                "step size; unless given, the method's: error for rkc, displacement for euler "
                "and midpoint (and displacement alone means euler)"),
      choiceKey(&P::integrator, &P::Integrator::slip_bound, "integrator", "slip_bound",
                "step = \"displacement\": the contact slips disp_max bounds (set by "
                "physics.conventions unless given)"),
      choiceKey(&P::integrator, &P::Integrator::stage_contacts, "integrator", "stage_contacts",
                "the contacts whose springs a step integrates, for schemes with stages (set by "
                "physics.conventions unless given)"),
      choiceKey(&P::integrator, &P::Integrator::slip_source, "integrator", "slip_source",
                "step = \"displacement\": whose velocities give the contact slip it bounds (set "
                "by physics.conventions unless given)"),
      numberKey(&P::integrator, &P::Integrator::tolerance, "integrator", "tolerance",
                {0, 0.1, true, false},
                "step = \"error\": largest local error of a step, on positions and contact "
                "springs [a]"),
      choiceKey(&P::integrator, &P::Integrator::error_model, "integrator", "error_model",
                "step = \"error\": how the error of contact springs is estimated"),
      choiceKey(&P::integrator, &P::Integrator::spring_onset, "integrator", "spring_onset",
                "step = \"error\": the step in which a contact spring first loads"),
      choiceKey(&P::integrator, &P::Integrator::spring_release, "integrator", "spring_release",
                "step = \"error\": the step in which a loaded contact spring is released"),

      numberKey(&P::solver, &P::Solver::tolerance, "solver", "tolerance", {0, 1e-2, true, false},
                "PCG relative residual (stress control: of the combined velocities, shared "
                "by the two right-hand sides)"),
      numberKey(&P::solver, &P::Solver::max_iterations, "solver", "max_iterations", {1, 1e7},
                "PCG iteration cap"),
      choiceKey(&P::solver, &P::Solver::preconditioner, "solver", "preconditioner",
                "PCG preconditioner"),
      choiceKey(&P::solver, &P::Solver::sweep_order, "solver", "sweep_order",
                "sgs/dilu sweep order"),
      choiceKey(&P::solver, &P::Solver::columns, "solver", "columns", "split PCG right-hand sides"),
      choiceKey(&P::solver, &P::Solver::pcg, "solver", "pcg", "sgs/dilu PCG form"),
      choiceKey(&P::solver, &P::Solver::warm_start, "solver", "warm_start", "PCG initial guess"),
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

}  // namespace shearjam::keys
