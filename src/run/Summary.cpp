// SPDX-License-Identifier: BSD-3-Clause
#include "run/Summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "io/SeriesFile.hpp"
#include "run/CorrelationSampling.hpp"
#include "sim/Correlation.hpp"
#include "sim/RunState.hpp"
#include "sim/Simulation.hpp"
#include "sim/Statistics.hpp"
#include "sim/SteadyState.hpp"
#include "sim/Version.hpp"

namespace shearjam {
namespace {

/// The bins of c(r) summed over the rows from `fromRow` on (rows of `bins` each).
std::vector<double> sumRows(const std::vector<double>& rows, std::size_t bins,
                            std::size_t fromRow) {
  std::vector<double> sum(bins, 0.0);
  for (std::size_t i = fromRow * bins; i + bins <= rows.size(); i += bins)
    for (std::size_t k = 0; k < bins; ++k) sum[k] += rows[i + k];
  return sum;
}

/// [from, end) of a column.
std::vector<double> tail(const std::vector<double>& v, std::size_t from) {
  return std::vector<double>(v.begin() + std::min(from, v.size()), v.end());
}

}  // namespace

RunSummary summarize(const Simulation& sim, const RunState& st, const Params& params,
                     double wallSeconds) {
  const Samples& all = st.samples;
  // The series whose error is η_r's: the rows' rates (stress control) or η_r (rate control).
  const std::vector<double>& judged = sim.stressControlled() ? all.rate : all.eta;
  const bool autoTransient = params.run.transientAuto();
  const std::size_t t0 = autoTransient ? static_cast<std::size_t>(equilibrationStart(judged)) : 0;
  const std::vector<double> time = tail(all.time, t0);
  auto average = [&](const std::vector<double>& v) { return blockAverage(tail(v, t0), time); };
  const MeanError mEta = average(all.eta), mRate = average(all.rate), mN1 = average(all.n1),
                  mN2 = average(all.n2), mP = average(all.pressure), mZ = average(all.z),
                  mF = average(all.frictional);
  RunSummary r;
  // η_r = σ/(η0⟨γ̇⟩) over the averaging window (the time-weighted mean of the rows).
  const Interval window = autoTransient        ? all.windowFrom(t0)
                          : st.steady.time > 0 ? st.steady
                                               : st.total;
  const StressReport parts = window.time > 0 ? window.mean() : StressReport{};
  r.eta_r = window.time > 0 ? sim.relativeViscosity(parts.total(), window.rate()) : 0;
  r.shearRate = window.time > 0 ? window.rate() / sim.rateUnit() : 0;
  r.shearStress = sim.shearStress(parts.total(), window.time > 0 ? window.rate() : 0);
  r.stress = parts;
  // Stress control: the error of η_r = σ/(η0⟨γ̇⟩) is that of ⟨γ̇⟩; rate control: that of σ.
  const MeanError& mErr = sim.stressControlled() ? mRate : mEta;
  r.blockSize = mErr.blockSize, r.errConverged = mErr.plateau, r.samples = mEta.samples;
  r.shearRateErr = mRate.error / sim.rateUnit();
  r.eta_r_err = sim.stressControlled() ? std::fabs(r.eta_r) * mRate.error / std::fabs(mRate.mean)
                                       : mEta.error;
  r.N1 = mN1.mean, r.N1_err = mN1.error, r.N2 = mN2.mean, r.N2_err = mN2.error;
  r.pressure = mP.mean, r.pressure_err = mP.error, r.Z = mZ.mean, r.Z_err = mZ.error;
  r.frictionalFraction = mF.mean, r.frictionalFraction_err = mF.error;
  r.N1ErrConverged = mN1.plateau, r.N2ErrConverged = mN2.plateau;
  r.pressureErrConverged = mP.plateau, r.ZErrConverged = mZ.plateau;
  r.frictionalFractionErrConverged = mF.plateau;
  r.stickingFraction = average(all.sticking).mean;
  r.rollingCappedFraction = average(all.rolling).mean;
  r.jammed = st.jammed != 0;
  r.strain = sim.strain(), r.strainAveraged = window.strain;
  r.transientAuto = autoTransient;
  r.transientStrain =
      autoTransient ? (t0 > 0 && t0 <= all.strain.size() ? all.strain[t0 - 1] : st.startStrain) -
                          st.startStrain
                    : params.run.transient_strain;
  const SteadyVerdict verdict = judgeSteady(tail(judged, t0), time, mErr);
  r.steady = verdict.steady && !r.jammed;
  r.steadyReason = r.jammed ? "shear-jammed: no steady flow" : verdict.reason;
  r.drift = verdict.drift;
  r.kn = sim.kn() / sim.rateUnit();
  r.steps = sim.steps();
  r.rejectedSteps = sim.rejectedSteps();
  r.redoCauses = sim.redoCounts();
  r.wallSeconds = wallSeconds;
  r.cgIterationsMean =
      st.total.steps ? static_cast<double>(st.total.cgIterations) / st.total.steps : 0;
  r.evaluations = sim.evaluations();
  r.cgIterationsPerEvaluation =
      r.evaluations ? static_cast<double>(st.total.cgIterations) / r.evaluations : 0;
  r.maxOverlap = st.total.maxOverlap;
  const std::size_t bins = correlationBins(sim.box());
  const std::vector<double> sums =
      autoTransient ? sumRows(st.correlationSums, bins, t0) : st.correlationSums;
  const std::vector<double> counts =
      autoTransient ? sumRows(st.correlationCounts, bins, t0) : st.correlationCounts;
  const CorrelationFit fit = fitExponential(sums, counts, kCorrelationBin);
  r.correlationLength = fit.xi, r.correlationLengthErr = fit.xiErr;
  r.correlationAlpha = fit.alpha, r.correlationPoints = fit.points;
  r.correlationSums = sums, r.correlationCounts = counts;
  return r;
}

std::string summaryJson(const Params& params, const RunSummary& r, int rattlerThreshold) {
  const bool pa = params.physics.F0 > 0;
  std::string t = "{\n";
  auto field = [&](const char* name, double v) {  // JSON has no inf or NaN: null
    t += std::isfinite(v) ? fmt::format("  \"{}\": {:.10g},\n", name, v)
                          : fmt::format("  \"{}\": null,\n", name);
  };
  auto flag = [&](const char* name, bool v) {
    t += fmt::format("  \"{}\": {},\n", name, v ? "true" : "false");
  };
  t += fmt::format("  \"control\": \"{}\",\n  \"jammed\": {},\n",
                   choice::name(params.shear.control), r.jammed ? "true" : "false");
  t += fmt::format("  \"steady\": {},\n  \"steady_reason\": \"{}\",\n", r.steady ? "true" : "false",
                   r.steadyReason);
  field("drift_sigmas", r.drift);
  field("transient_strain", r.transientStrain);
  flag("transient_auto", r.transientAuto);
  field("eta_r", r.eta_r);
  field("eta_r_err", r.eta_r_err);
  t += fmt::format("  \"eta_r_block_size\": {},\n  \"eta_r_err_converged\": {},\n", r.blockSize,
                   r.errConverged ? "true" : "false");
  field("shear_rate", r.shearRate);
  field("shear_rate_err", r.shearRateErr);
  field("shear_stress", r.shearStress);
  field("N1", r.N1), field("N1_err", r.N1_err), flag("N1_err_converged", r.N1ErrConverged);
  field("N2", r.N2), field("N2_err", r.N2_err), flag("N2_err_converged", r.N2ErrConverged);
  field("pressure", r.pressure), field("pressure_err", r.pressure_err);
  flag("pressure_err_converged", r.pressureErrConverged);
  t += fmt::format("  \"stress_unit\": \"{}\",\n  \"rate_unit\": \"{}\",\n",
                   pa ? "sigma0 = F0/(6 pi a^2)" : "eta0*gammadot",
                   pa ? "gammadot0 = F0/(6 pi eta0 a^2)" : "the imposed rate");
  if (params.units.given()) {
    const double s0 = params.units.sigma0_Pa(), g0 = params.units.rate0_per_s();
    field("sigma0_Pa", s0), field("gammadot0_per_s", g0);
    field("shear_stress_Pa", r.shearStress * s0), field("shear_rate_per_s", r.shearRate * g0);
  }
  field("Z", r.Z), field("Z_err", r.Z_err), flag("Z_err_converged", r.ZErrConverged);
  t += fmt::format("  \"rattler_threshold\": {},\n", rattlerThreshold);
  field("frictional_fraction", r.frictionalFraction);
  field("frictional_fraction_err", r.frictionalFraction_err);
  flag("frictional_fraction_err_converged", r.frictionalFractionErrConverged);
  field("sticking_fraction", r.stickingFraction);
  field("rolling_capped_fraction", r.rollingCappedFraction);
  for (int p = 0; p < kStressParts; ++p)
    field(("sigma_xy_" + std::string(kStressPartNames[p])).c_str(), r.stress.part[p].xy);
  for (int p = 0; p < kStressParts; ++p)
    t += fmt::format("  \"stress_{}\": [{}],\n", kStressPartNames[p],
                     csvComponents(r.stress.part[p]));
  t += "  \"stress_components\": \"xx,yy,zz,xy,xz,yz (particle parts)\",\n";
  field("max_overlap", r.maxOverlap), field("kn", r.kn);
  field("strain", r.strain), field("strain_averaged", r.strainAveraged);
  t += fmt::format("  \"samples\": {},\n  \"steps\": {},\n  \"rejected_steps\": {},\n", r.samples,
                   r.steps, r.rejectedSteps);
  // Why they were redone: the worst error's place at a contact onset, a release, a Coulomb cone
  // change, none of these, or an unusable trial (perf/NOTES.md, issue 34).
  for (int c = 0; c < kRedoCauses; ++c)
    t += fmt::format("  \"rejected_steps_{}\": {},\n", redoCauseName(static_cast<RedoCause>(c)),
                     r.redoCauses.n[c]);
  // c(r) = α exp(−r/ξ) of the mean non-affine velocities over each output interval.
  field("correlation_length", r.correlationLength);
  field("correlation_length_err", r.correlationLengthErr);
  field("xi_over_2a", r.correlationLength / 2), field("correlation_alpha", r.correlationAlpha);
  t += fmt::format("  \"correlation_fit_points\": {},\n", r.correlationPoints);
  field("correlation_window_strain", params.run.output_strain);
  field("wall_seconds", r.wallSeconds), field("cg_iterations_mean", r.cgIterationsMean);
  t += fmt::format("  \"velocity_evaluations\": {},\n", r.evaluations);
  field("cg_iterations_per_evaluation", r.cgIterationsPerEvaluation);
  t += fmt::format("  \"threads\": {},\n  \"input\": {}\n}}\n", hostConcurrency(), toJson(params));
  return t;
}

}  // namespace shearjam
