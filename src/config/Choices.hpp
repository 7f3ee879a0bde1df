// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Choices.hpp
/// Every input key that takes one of a few words is an enum here, with one table of
/// {value, name, help}. The parser, --help, toToml/toJson and the error messages read the table
/// (config/KeyTable.cpp); the code compares enum values, never strings.
#include <optional>
#include <string>

namespace shearjam::choice {

template <class E>
struct Entry {
  E value;
  const char* name;  ///< the word in an input file
  const char* help;  ///< one line for --help
};

/// Table<E>::entries lists every value of E; each enum below specializes it.
template <class E>
struct Table;

/// The input word of a value.
template <class E>
const char* name(E value) {
  for (const auto& e : Table<E>::entries)
    if (e.value == value) return e.name;
  return "?";
}

/// The value of an input word, or nothing when the word is not one of E's.
template <class E>
std::optional<E> parse(const std::string& word) {
  for (const auto& e : Table<E>::entries)
    if (word == e.name) return e.value;
  return std::nullopt;
}

// ---- physics ----------------------------------------------------------------------------------

enum class RepulsionScaling { Plain, Derjaguin, Lfdem };
template <>
struct Table<RepulsionScaling> {
  static constexpr Entry<RepulsionScaling> entries[] = {
      {RepulsionScaling::Plain, "plain", "F0 e^(-h/lambda)"},
      {RepulsionScaling::Derjaguin, "derjaguin",
       "F0 a_ij/a e^(-h/lambda), a_ij = 2 a_i a_j/(a_i+a_j)"},
      {RepulsionScaling::Lfdem, "lfdem",
       "F0 a_i a_j/((a_i+a_j) a) e^(-h/lambda), LF_DEM's (F0/2 between two radius-a spheres)"}};
};

enum class Stresslet { Dipole, Resistance };
template <>
struct Table<Stresslet> {
  static constexpr Entry<Stresslet> entries[] = {
      {Stresslet::Dipole, "dipole", "-sym(r_ij (x) F_lub), lever a_i+a_j+h"},
      {Stresslet::Resistance, "resistance",
       "Jeffrey's X^G..Y^M 1/xi and log terms, lever a_i+a_j (LF_DEM's route)"}};
};

enum class Conventions { Shearjam, Lfdem };
template <>
struct Table<Conventions> {
  static constexpr Entry<Conventions> entries[] = {
      {Conventions::Shearjam, "shearjam", "the complete model (docs/model.md)"},
      {Conventions::Lfdem, "lfdem", "LF_DEM's choices (docs/conventions.md)"}};
};

enum class OneBodyStresslet { Einstein, None };
template <>
struct Table<OneBodyStresslet> {
  static constexpr Entry<OneBodyStresslet> entries[] = {
      {OneBodyStresslet::Einstein, "einstein",
       "(20/3) pi eta a^3 E_inf per sphere (+2.5 phi in eta_r)"},
      {OneBodyStresslet::None, "none", "none (LF_DEM)"}};
};

enum class SqueezeLogTerm { Included, Dropped };
template <>
struct Table<SqueezeLogTerm> {
  static constexpr Entry<SqueezeLogTerm> entries[] = {
      {SqueezeLogTerm::Included, "included", "Jeffrey-Onishi's 1/xi and log(1/xi)"},
      {SqueezeLogTerm::Dropped, "dropped", "1/xi alone (LF_DEM)"}};
};

enum class StressletLever { Separation, Contact };
template <>
struct Table<StressletLever> {
  static constexpr Entry<StressletLever> entries[] = {
      {StressletLever::Separation, "separation", "|r_ij|"},
      {StressletLever::Contact, "contact",
       "a_i+a_j (LF_DEM: Jeffrey's G, H, M; needs stresslet = resistance)"}};
};

enum class SpringScaling { None, MeanRadius };
template <>
struct Table<SpringScaling> {
  static constexpr Entry<SpringScaling> entries[] = {
      {SpringScaling::None, "none", "k_n, k_t, k_r as given"},
      {SpringScaling::MeanRadius, "mean_radius", "times (a_i+a_j)/(2a) (LF_DEM)"}};
};

enum class RollingLever { Reduced, Radii };
template <>
struct Table<RollingLever> {
  static constexpr Entry<RollingLever> entries[] = {
      {RollingLever::Reduced, "reduced", "a_ij n x F_r on i and -a_ij n x F_r on j"},
      {RollingLever::Radii, "radii", "a_i n x F_r on i and -a_j n x F_r on j (LF_DEM)"}};
};

enum class SpringTurning { Rotate, Project };
template <>
struct Table<SpringTurning> {
  static constexpr Entry<SpringTurning> entries[] = {
      {SpringTurning::Rotate, "rotate",
       "both stretches turned onto the contact's tangent plane, keeping their length (Luding "
       "2008)"},
      {SpringTurning::Project, "project",
       "the sliding stretch projected onto the tangent plane, shortening; the rolling one left "
       "as it is (LF_DEM)"}};
};

enum class KnSoftening { Always, Transient };
template <>
struct Table<KnSoftening> {
  static constexpr Entry<KnSoftening> entries[] = {
      {KnSoftening::Always, "always", "k_n follows the overlaps both ways"},
      {KnSoftening::Transient, "transient",
       "softens only during run.transient_strain, then only stiffens"}};
};

// ---- shear ------------------------------------------------------------------------------------

enum class Control { Stress, Rate };
template <>
struct Table<Control> {
  static constexpr Entry<Control> entries[] = {
      {Control::Stress, "stress", "imposed shear stress shear.stress"},
      {Control::Rate, "rate", "imposed shear rate shear.rate"}};
};

// ---- integrator -------------------------------------------------------------------------------

enum class Method { Euler, Midpoint, Heun, Rkc };
template <>
struct Table<Method> {
  static constexpr Entry<Method> entries[] = {
      {Method::Euler, "euler", "explicit Euler"},
      {Method::Midpoint, "midpoint", "explicit midpoint: U at Y0 + dt/2 U0, then Y0 + dt U"},
      {Method::Heun, "heun",
       "predictor-corrector (LF_DEM's): U1 at Y0 + dt U0, then Y0 + dt (U0 + U1)/2"},
      {Method::Rkc, "rkc", "Runge-Kutta-Chebyshev with integrator.stages"}};
};

enum class StepRule { Displacement, Error };
template <>
struct Table<StepRule> {
  static constexpr Entry<StepRule> entries[] = {
      {StepRule::Displacement, "displacement", "disp_max over the largest speed or contact slip"},
      {StepRule::Error, "error", "the Euler-midpoint difference held below integrator.tolerance"}};
};

enum class SlipBound { Friction, Sliding };
template <>
struct Table<SlipBound> {
  static constexpr Entry<SlipBound> entries[] = {
      {SlipBound::Friction, "friction",
       "both slips (sliding and rolling) whenever friction acts (the published runs' rule)"},
      {SlipBound::Sliding, "sliding",
       "the sliding slip alone, the rolling slip never (LF_DEM's rule)"}};
};

enum class SlipSource { Start, LastStep };
template <>
struct Table<SlipSource> {
  static constexpr Entry<SlipSource> entries[] = {
      {SlipSource::Start, "start", "the velocities at the step's start"},
      {SlipSource::LastStep, "last_step",
       "the velocities the last step moved with, on its last stage's contacts (heun: the "
       "predictor-corrector mean; LF_DEM's rule, System::updateInteractions)"}};
};

enum class StageContacts { Start, StageBreaks, Stage };
template <>
struct Table<StageContacts> {
  static constexpr Entry<StageContacts> entries[] = {
      {StageContacts::Start, "start",
       "the step's start contacts, their springs kept through the step"},
      {StageContacts::StageBreaks, "stage_breaks",
       "a contact the last stage found parted loses its spring"},
      {StageContacts::Stage, "stage",
       "the last stage's contacts: parted ones lose their spring, new ones start one (LF_DEM's "
       "corrector, Interaction::updateState)"}};
};

enum class ErrorModel { Smooth, Stiff, Cones };
template <>
struct Table<ErrorModel> {
  static constexpr Entry<ErrorModel> entries[] = {
      {ErrorModel::Smooth, "smooth", "every term in full; a redo assumes the error O(dt^2)"},
      {ErrorModel::Stiff, "stiff",
       "a contact spring's stretch term at most its Coulomb cone's diameter 2 mu F_n / k; a "
       "redo assumes O(dt)"},
      {ErrorModel::Cones, "cones",
       "the stretch terms bounded as stiff; a redo assumes O(dt) only when a spring with a "
       "finite cone sets the error (so smooth, bit for bit, at mu = inf)"}};
};

enum class SpringOnset { Touches, Bounded, Free };
template <>
struct Table<SpringOnset> {
  static constexpr Entry<SpringOnset> entries[] = {
      {SpringOnset::Touches, "touches",
       "as bounded, and a step runs at most 2 x 0.9 tolerance / slip past the predicted touch "
       "of an approaching pair (h / -dh/dt; without a critical load, where its springs start "
       "at the touch)"},
      {SpringOnset::Bounded, "bounded",
       "a step in which a spring first loads is at most 2 x 0.9 tolerance / its slip speed at "
       "the step's start"},
      {SpringOnset::Free, "free", "the step as the error controller proposes it"}};
};

enum class SpringRelease { Bounded, Free };
template <>
struct Table<SpringRelease> {
  static constexpr Entry<SpringRelease> entries[] = {
      {SpringRelease::Bounded, "bounded",
       "a step runs at most 4 x 0.9 tolerance / J past the predicted release of a loaded "
       "spring, J the velocity jump its vanishing force gives"},
      {SpringRelease::Free, "free", "the step as the error controller proposes it"}};
};

// ---- solver -----------------------------------------------------------------------------------

enum class Preconditioner { Auto, BlockJacobi, Sgs, Dilu };
template <>
struct Table<Preconditioner> {
  static constexpr Entry<Preconditioner> entries[] = {
      {Preconditioner::Auto, "auto", "the one perf/NOTES.md measured best on this backend"},
      {Preconditioner::BlockJacobi, "block_jacobi", "the 6x6 diagonal blocks"},
      {Preconditioner::Sgs, "sgs", "symmetric block Gauss-Seidel"},
      {Preconditioner::Dilu, "dilu", "block diagonal-ILU"}};
};

enum class SweepOrder { Auto, Colors, Domains, Pipeline };
template <>
struct Table<SweepOrder> {
  static constexpr Entry<SweepOrder> entries[] = {
      {SweepOrder::Auto, "auto",
       "the one solver.columns asks for on host backends, colors on GPUs"},
      {SweepOrder::Colors, "colors", "one color after the other"},
      {SweepOrder::Domains, "domains", "one domain per thread, then a colored interface"},
      {SweepOrder::Pipeline, "pipeline",
       "one domain per thread, swept at once, each row waiting for its partners in the others"}};
};

enum class Columns { Auto, Fused, Sequential, Threads, Team };
template <>
struct Table<Columns> {
  static constexpr Entry<Columns> entries[] = {
      {Columns::Auto, "auto",
       "threads on one thread or below 2000 particles per thread, else team, on host backends; "
       "fused on GPUs and with an explicit sweep_order"},
      {Columns::Fused, "fused", "all right-hand sides in every kernel"},
      {Columns::Sequential, "sequential", "one after the other"},
      {Columns::Threads, "threads",
       "one per host thread, each swept over one domain, no launches (whatever sweep_order says)"},
      {Columns::Team, "team",
       "every host thread on each in turn, one pipelined domain each, one launch per solve "
       "(whatever sweep_order says)"}};
};

enum class Pcg { Auto, Eisenstat, Plain };
template <>
struct Table<Pcg> {
  static constexpr Entry<Pcg> entries[] = {
      {Pcg::Auto, "auto", "per backend"},
      {Pcg::Eisenstat, "eisenstat", "Eisenstat's trick: no operator pass per iteration"},
      {Pcg::Plain, "plain", "textbook PCG"}};
};

enum class WarmStart { Extrapolate, Previous };
template <>
struct Table<WarmStart> {
  static constexpr Entry<WarmStart> entries[] = {
      {WarmStart::Extrapolate, "extrapolate", "the line through the last two solutions"},
      {WarmStart::Previous, "previous", "the last solution"}};
};

}  // namespace shearjam::choice
