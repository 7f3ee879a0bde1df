// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Params.hpp
/// Every input key of a run, parsed once into plain data. Lengths in units of the small radius a;
/// forces in F0 (or 6πη0a²γ̇ when F0 = 0); stresses in σ0 = F0/(6πa²); rates in γ̇0 = F0/(6πη0a²).
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/Choices.hpp"

namespace shearjam {

/// Bad input: the message names the file, the key and the allowed values.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Params {
  struct System {
    std::int64_t N = 500;                ///< number of particles
    double phi = 0.50;                   ///< solid volume fraction
    double size_ratio = 1.4;             ///< large/small radius
    double small_volume_fraction = 0.5;  ///< share of the solid volume in small particles
    std::int64_t seed = 1;               ///< random seed of the initial configuration
    std::string configuration;           ///< start from this file instead ("" = generate)
  } system;

  struct Physics {
    double mu_s = 1.0;                 ///< sliding friction coefficient (kInfinity = never slides)
    double mu_r = 0.0;                 ///< rolling friction coefficient (kInfinity = never rolls)
    double F0 = 1.0;                   ///< repulsion amplitude [F0]; 0 = none (rate control only)
    double debye_length = 0.01;        ///< repulsion screening length λ [a]
    double kn = 0.0;                   ///< normal stiffness [force unit / a]; 0 = "auto"
    double kt_ratio = 0.5;             ///< k_t / k_n
    double kr_ratio = 0.5;             ///< k_r / k_n
    double lub_cutoff = 0.5;           ///< ξ_max: lubrication acts for 2h/(a_i+a_j) < ξ_max
    double lub_regularization = 1e-3;  ///< δ in 1/(ξ+δ) and log(1/(ξ+δ))
    /// The words of these choices and what each means: config/Choices.hpp.
    choice::RepulsionScaling repulsion_scaling = choice::RepulsionScaling::Plain;
    choice::Stresslet stresslet = choice::Stresslet::Dipole;  ///< lubrication stresslet
    /// Model conventions (docs/conventions.md); they set the defaults of the keys below,
    /// which win when given.
    choice::Conventions conventions = choice::Conventions::Shearjam;
    choice::OneBodyStresslet one_body_stresslet = choice::OneBodyStresslet::Einstein;
    choice::SqueezeLogTerm squeeze_log_term = choice::SqueezeLogTerm::Included;  ///< X^A's log(1/ξ)
    /// lever of the E∞ forcing and the stresslet
    choice::StressletLever stresslet_lever = choice::StressletLever::Separation;
    choice::SpringScaling spring_scaling = choice::SpringScaling::None;
    choice::RollingLever rolling_lever = choice::RollingLever::Reduced;  ///< rolling couple
    /// how a contact's stretches follow its turning normal
    choice::SpringTurning spring_turning = choice::SpringTurning::Rotate;
    double overlap_target = 0.03;  ///< largest overlap/a that kn = "auto" aims to hold
    /// when kn = "auto" may soften (transient: after run.transient_strain k_n only rises, so
    /// the averaged window keeps one contact model)
    choice::KnSoftening kn_softening = choice::KnSoftening::Always;
    double critical_load = 0.0;  ///< F_CL [force unit]: friction only beyond it; 0 = always

    bool frictional() const { return mu_s > 0 || mu_r > 0; }

    bool knAuto() const { return kn == 0.0; }
  } physics;

  struct Shear {
    choice::Control control = choice::Control::Stress;
    double stress = 10.0;  ///< imposed σ_xy [σ0] (stress control)
    double rate = 1.0;     ///< imposed γ̇ [γ̇0] (rate control)

    double jam_viscosity = 1e6;  ///< η_r beyond which a run is shear-jammed (stops)

    bool stressControlled() const { return control == choice::Control::Stress; }
  } shear;

  /// Physical scales, only to report σ in Pa and γ̇ in 1/s beside the reduced units.
  struct Units {
    double force_nN = 0;       ///< F0 [nN]
    double radius_um = 0;      ///< a [µm]
    double viscosity_Pas = 0;  ///< η0 [Pa s]

    bool given() const { return force_nN > 0 && radius_um > 0 && viscosity_Pas > 0; }
    /// σ0 = F0/(6π a²) [Pa]
    double sigma0_Pa() const {
      return force_nN * 1e-9 / (6 * 3.141592653589793 * radius_um * radius_um * 1e-12);
    }
    /// γ̇0 = F0/(6π η0 a²) = σ0/η0 [1/s]
    double rate0_per_s() const { return sigma0_Pa() / viscosity_Pas; }
  } units;

  struct Run {
    double strain = 5.0;             ///< total strain
    double transient_strain = 1.0;   ///< strain excluded from averages; < 0 = "auto"
    double output_strain = 0.05;     ///< strain between series rows / trajectory frames
    double checkpoint_strain = 0.5;  ///< strain between checkpoints
    double strain_max = 0;           ///< go on past `strain` until steady, up to this; 0 = no
    double overlap_abort = 0.25;     ///< stop with a diagnostic when an overlap exceeds this [a]
    std::int64_t rattler_threshold = 0;  ///< contacts to count in Z; 0 = auto (4 or 2)

    /// "auto": the run picks its transient from the series (sim/SteadyState.hpp).
    bool transientAuto() const { return transient_strain < 0; }
  } run;

  struct Integrator {
    /// disp_max of the "displacement" rule, its default (what Euler and midpoint ran with).
    static constexpr double kDisplacementRuleMax = 1e-3;

    /// Euler, midpoint (predictor–corrector) or Runge–Kutta–Chebyshev (`stages`).
    /// The defaults are rkc's (issue 22: 3–20× fewer steps than the displacement rule at
    /// the same answers); an input that names a method or a step rule without the other keys
    /// gets what it ran with before them (parseParams).
    choice::Method method = choice::Method::Rkc;
    /// method = "rkc": solves per step (its stability ≈ 0.65 s²); 0 = "auto" (each step's
    /// fewest for its dt and the estimated spectral radius)
    std::int64_t stages = 0;
    /// Largest non-affine displacement per step [a]; with step = "error" only a bound.
    double disp_max = 0.05;
    /// displacement: dt = disp_max / (largest speed); error: the step of the embedded
    /// Euler–midpoint error estimate (docs/model.md §Time integration; disp_max then bounds it).
    choice::StepRule step = choice::StepRule::Error;
    /// step = "displacement": which contact slips disp_max bounds (step = "error": those of the
    /// springs that act; its error estimate holds the rest)
    choice::SlipBound slip_bound = choice::SlipBound::Friction;
    /// step = "displacement": the velocities whose contact slips it bounds
    choice::SlipSource slip_source = choice::SlipSource::Start;
    /// the contacts the step's final advance integrates (schemes with stages)
    choice::StageContacts stage_contacts = choice::StageContacts::Start;
    double tolerance = 1e-3;  ///< step = "error": largest local error per step [a]
    /// step = error: stiff bounds a spring's stretch term by its Coulomb cone's diameter, which
    /// a capped force cannot exceed, and a redo assumes O(dt), as a young spring's loading gives;
    /// cones (the default since session 30) does so only where a finite cone's spring sets the
    /// error: 1.2-1.3x less CG work at the same answers (perf/NOTES.md, issue 34)
    choice::ErrorModel error_model = choice::ErrorModel::Cones;
    /// step = error: bounded (the default of sessions 32-33; since session 33 at infinite
    /// cones too) shortens the step in which a spring first loads, which the controller cannot
    /// foresee and which caused most redos: 5-8% redone instead of 27-28%; touches (the
    /// default since session 34) also ends a step soon after an approaching pair's predicted
    /// touch (perf/NOTES.md, issue 34)
    choice::SpringOnset spring_onset = choice::SpringOnset::Touches;
    /// step = error: bounded (the default since session 33) ends a step soon after a loaded
    /// spring's predicted release, where its force vanishes at once; at mu_s = inf such jumps
    /// caused most redos (perf/NOTES.md, issue 34)
    choice::SpringRelease spring_release = choice::SpringRelease::Bounded;

    bool errorControlled() const { return step == choice::StepRule::Error; }
    /// stiff and cones: a spring's stretch term is at most its cone's diameter.
    bool conesBoundStretches() const { return error_model != choice::ErrorModel::Smooth; }
    bool boundsSpringOnsets() const {
      return errorControlled() && spring_onset != choice::SpringOnset::Free;
    }
    bool boundsTouches() const {
      return errorControlled() && spring_onset == choice::SpringOnset::Touches;
    }
    bool boundsSpringReleases() const {
      return errorControlled() && spring_release == choice::SpringRelease::Bounded;
    }
    bool autoStages() const { return stages == 0; }
  } integrator;

  struct Solver {
    double tolerance = 1e-6;             ///< PCG relative residual (why 1e-6: docs/model.md)
    std::int64_t max_iterations = 2000;  ///< PCG iteration cap (error beyond it)
    /// auto: per backend (kernels/solver/SolverTraits.hpp)
    choice::Preconditioner preconditioner = choice::Preconditioner::Auto;
    choice::SweepOrder sweep_order = choice::SweepOrder::Auto;  ///< Gauss–Seidel/DILU order
    /// split PCG right-hand sides (kernels/solver/SolverTraits.hpp, ColumnSolve)
    choice::Columns columns = choice::Columns::Auto;
    choice::Pcg pcg = choice::Pcg::Auto;  ///< Gauss–Seidel/DILU PCG form
    choice::WarmStart warm_start = choice::WarmStart::Extrapolate;  ///< PCG initial guess
    /// Gauss–Seidel/DILU: refactor the pivots D̃ at every this many steps (and at each new sweep
    /// order); the solves between keep them (perf/NOTES.md: the same iterations up to 20)
    std::int64_t refactor_interval = 10;
  } solver;

  struct Neighbor {
    double skin = 0.3;  ///< Verlet skin [a]; rebuild when a particle moved skin/2
  } neighbor;

  /// Each key the input and its --set options left out ("section.key"), with the value
  /// parseParams gave it (its default, or what the keys given imply). Params built in code leave
  /// it empty. A restart takes those still at that value from the checkpoint's run
  /// (continuedParams), so a default changed since does not change the run.
  std::map<std::string, std::string> defaulted;
};

/// Reads a TOML input file, applies `--set section.key=value` overrides, validates everything.
/// Throws InputError naming the file (or "--set"), the key and the allowed values.
Params loadParams(const std::string& path, const std::vector<std::string>& overrides = {});

/// Parses TOML text (origin names it in errors) on top of the defaults.
Params parseParams(const std::string& tomlText, const std::string& origin,
                   const std::vector<std::string>& overrides = {});

/// Applies one "section.key=value" assignment (value in TOML syntax, or a bare word).
void applyOverride(Params& params, const std::string& assignment);

/// The resolved input a checkpoint holds (toToml's text). A key it lacks was added after the
/// checkpoint was written: it takes the value that reproduces the code of then (where a key's
/// default has changed since; else today's default).
Params parseResolvedInput(const std::string& tomlText, const std::string& origin);

/// The run a restart continues: `requested`, with each key it left out (Params::defaulted) and
/// still holds at the value parsing gave it taken from `checkpointRun`. run.strain, run.strain_max
/// and run.checkpoint_strain always stay `requested`'s. Each key so taken whose value differs from
/// `requested`'s is added to `kept` as "section.key = value".
Params continuedParams(const Params& requested, const Params& checkpointRun,
                       std::vector<std::string>* kept = nullptr);

/// Sets every convention key (one_body_stresslet, squeeze_log_term, stresslet_lever, stresslet,
/// spring_scaling, rolling_lever, spring_turning, repulsion_scaling, integrator.slip_bound, and
/// under the displacement rule integrator.slip_source and stage_contacts) to physics.conventions'
/// choice, as an input
/// that names only `conventions` gets them. Params built in code call it after setting
/// `conventions`, which alone changes nothing.
void presetConventions(Params& params);

/// Cross-key checks (F0 = 0 needs rate control, μ_r > 0 needs k_r > 0, ...).
void validate(const Params& params, const std::string& origin);

/// The fully resolved input, as TOML text and as a JSON object.
std::string toToml(const Params& params);
std::string toJson(const Params& params);

/// "section.key" of every known key (for --help and did-you-mean).
std::vector<std::string> knownKeys();

/// One line per key: name, default, allowed range, meaning (for `shearjam --help`).
std::string describeKeys();

}  // namespace shearjam
