// SPDX-License-Identifier: BSD-3-Clause
#include "run/Run.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <vector>

#include "io/Checkpoint.hpp"
#include "io/CorrelationTable.hpp"
#include "io/LfdemFile.hpp"
#include "io/SeriesFile.hpp"
#include "io/TextFile.hpp"
#include "io/Trajectory.hpp"
#include "observables/VelocityCorrelation.hpp"
#include "sim/Correlation.hpp"
#include "sim/HostCopy.hpp"
#include "sim/RunState.hpp"
#include "sim/Simulation.hpp"
#include "sim/Statistics.hpp"
#include "sim/SteadyState.hpp"
#include "sim/Version.hpp"

namespace shearjam {
namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t g_signal = 0;
extern "C" void onSignal(int s) {
  g_signal = s;
}

/// SIGINT/SIGTERM only set a flag while a run is live; the loop checkpoints and stops between
/// steps. SA_RESTART: a signal during a write does not fail the write.
class SignalGuard {
 public:
  SignalGuard() {
    g_signal = 0;
    struct sigaction a {};
    a.sa_handler = onSignal;
    sigemptyset(&a.sa_mask);
    a.sa_flags = SA_RESTART;
    sigaction(SIGINT, &a, &oldInt_);
    sigaction(SIGTERM, &a, &oldTerm_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &oldInt_, nullptr);
    sigaction(SIGTERM, &oldTerm_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction oldInt_ {
  }, oldTerm_{};
};

class Progress {
 public:
  explicit Progress(double total) : total_(total), tty_(isatty(STDERR_FILENO)) {}
  void update(double strain, double eta, double elapsed) {
    const double frac = strain / total_;
    if (!tty_ && elapsed - last_ < 30 && frac < 1) return;
    last_ = elapsed;
    const double eta_s = frac > 0 ? elapsed * (1 - frac) / frac : 0;
    const std::string line =
        fmt::format("strain {:.3f}/{:.3f} ({:.0f}%)  eta_r {:.4g}  {:.1f} s/strain  ETA {:.0f} s",
                    strain, total_, 100 * frac, eta, strain > 0 ? elapsed / strain : 0, eta_s);
    if (tty_)
      std::cerr << '\r' << line << "   " << std::flush;
    else
      std::cerr << line << '\n';
  }
  void done() {
    if (tty_) std::cerr << '\n';
  }
  void setTotal(double total) { total_ = total; }

 private:
  double total_, last_ = -1e9;
  bool tty_;
};

constexpr double kCorrelationBin = 0.25;  ///< bin width of c(r) [a]

/// Mean non-affine velocities of the interval (N × 3, reported units), from the displacement.
View2<double> meanNonaffineVelocity(const Simulation& sim, double interval) {
  const View2<double>& D = sim.nonaffineDisplacement();
  View2<double> v("Run::meanNonaffineVelocity", D.extent(0), 3);
  const double scale = 1 / (interval * sim.rateUnit());
  Kokkos::parallel_for(
      "Run::meanNonaffineVelocity", RangePolicy(0, static_cast<int>(D.extent(0))),
      KOKKOS_LAMBDA(const int i) {
        for (int q = 0; q < 3; ++q) v(i, q) = D(i, q) * scale;
      });
  return v;
}

/// Bins of c(r): out to half the box's shortest side.
std::size_t correlationBins(const Box& b) {
  return static_cast<std::size_t>(0.5 * std::min({b.Lx, b.Ly, b.Lz}) / kCorrelationBin);
}

/// Adds one sample of the pair sums of c(r) into the run's bins; `perRow` (transient "auto")
/// appends it as a row of its own instead, to be summed once the transient is known.
void addCorrelationSample(const Simulation& sim, const View2<double>& v, RunState& st,
                          bool perRow) {
  const std::size_t bins = correlationBins(sim.box());
  View1<double> sums("Run::correlationSums", bins), counts("Run::correlationCounts", bins);
  addVelocityCorrelation(sim.box(), sim.configuration().x, v, kCorrelationBin, sums, counts);
  auto hs = Kokkos::create_mirror_view_and_copy(HostSpace(), sums);
  auto hc = Kokkos::create_mirror_view_and_copy(HostSpace(), counts);
  const std::size_t at = perRow ? st.correlationSums.size() : 0;
  st.correlationSums.resize(at + bins, 0.0), st.correlationCounts.resize(at + bins, 0.0);
  for (std::size_t k = 0; k < bins; ++k)
    st.correlationSums[at + k] += hs(k), st.correlationCounts[at + k] += hc(k);
}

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

/// Steady-state means and errors of a finished (or stopped) run, and whether it is steady.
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
  r.hydro = parts.hydro, r.repulsion = parts.repulsion, r.contact = parts.contact;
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
  auto field = [&](const char* name, double v) {
    t += fmt::format("  \"{}\": {:.10g},\n", name, v);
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
  field("sigma_xy_hydro", r.hydro.xy), field("sigma_xy_repulsion", r.repulsion.xy);
  field("sigma_xy_contact", r.contact.xy);
  t += fmt::format(
      "  \"stress_hydro\": [{}],\n  \"stress_repulsion\": [{}],\n"
      "  \"stress_contact\": [{}],\n  \"stress_components\": "
      "\"xx,yy,zz,xy,xz,yz (particle parts)\",\n",
      csvComponents(r.hydro), csvComponents(r.repulsion), csvComponents(r.contact));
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

}  // namespace

namespace {
const char* const kRunOutputs[] = {"summary.json",  "series.csv",      "correlation.csv",
                                   "trajectory.h5", "trajectory.xdmf", "checkpoint.h5",
                                   "error.txt",     "failed.h5"};
}

std::string runOutputIn(const std::string& dir) {
  for (const char* name : kRunOutputs)
    if (fs::exists(fs::path(dir) / name)) return name;
  return "";
}

void removeRunOutputs(const std::string& dir) {
  for (const char* name : kRunOutputs) fs::remove(fs::path(dir) / name);
}

Configuration initialConfiguration(const Params::System& system) {
  if (system.configuration.empty()) return generatePacking(system);
  if (fs::path(system.configuration).extension() == ".h5")
    return configurationOf(readCheckpoint(system.configuration).sim);
  return readLfDemConfiguration(system.configuration);
}

void requireSameInput(const Params& params, const std::string& checkpointInput,
                      const std::string& checkpointPath) {
  Params old = parseResolvedInput(checkpointInput, checkpointPath);
  old.run.strain = params.run.strain;  // may change: a restart can extend a run
  old.run.checkpoint_strain = params.run.checkpoint_strain;
  old.run.strain_max = params.run.strain_max;
  // Keys the run never reads may differ (a default that changed since the checkpoint).
  if (old.integrator.method != choice::Method::Rkc)
    old.integrator.stages = params.integrator.stages;
  if (!old.integrator.errorControlled()) old.integrator.tolerance = params.integrator.tolerance;
  std::istringstream a(toToml(old)), b(toToml(params));
  std::string lineA, lineB, section;
  while (std::getline(a, lineA) && std::getline(b, lineB)) {
    if (!lineA.empty() && lineA[0] == '[') section = lineA.substr(1, lineA.find(']') - 1);
    if (lineA == lineB) continue;
    const std::string key = lineB.substr(0, lineB.find(' '));
    throw InputError(fmt::format(
        "--restart {}: {}.{} differs from the checkpoint's run (checkpoint: \"{}\", now: \"{}\"); "
        "a restart may change only run.strain, run.strain_max and run.checkpoint_strain",
        checkpointPath, section, key, lineA, lineB));
  }
}

namespace {
/// Renames `path` to NAME.damaged.h5 (or .damaged-2.h5, ... if taken); returns the new path.
fs::path setAside(const fs::path& path) {
  fs::path aside = fs::path(path).replace_extension(".damaged.h5");
  for (int k = 2; fs::exists(aside); ++k)
    aside = fs::path(path).replace_extension(fmt::format(".damaged-{}.h5", k));
  fs::rename(path, aside);
  return aside;
}

/// The run `checkpoint` holds, continued with `requested`'s run length: keys `requested` left
/// out come from the checkpoint (each one a default changed since is told on stderr); the keys
/// it gives must match.
Params continuedRun(const Params& requested, const Checkpoint& c, const std::string& path) {
  std::vector<std::string> kept;
  const Params p = continuedParams(requested, parseResolvedInput(c.input, path), &kept);
  for (const std::string& k : kept)
    std::cerr << fmt::format("note: {} as the checkpoint's run (today's default differs)\n", k);
  requireSameInput(p, c.input, path);
  return p;
}
}  // namespace

RunSummary runSimulation(const Params& requested, const std::string& dir,
                         const std::string& checkpoint) {
  std::optional<Checkpoint> resumed;
  if (!checkpoint.empty()) resumed = readCheckpoint(checkpoint);
  const Params params = resumed ? continuedRun(requested, *resumed, checkpoint) : requested;
  const auto wallStart = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  };
  fs::create_directories(dir);
  writeFileAtomically(fs::path(dir) / "input.toml", toToml(params));
  const fs::path seriesPath = fs::path(dir) / "series.csv";
  const fs::path trajectoryPath = fs::path(dir) / "trajectory.h5";
  const fs::path checkpointPath = fs::path(dir) / "checkpoint.h5";

  RunState st;
  std::optional<Simulation> simHolder;
  std::optional<SeriesFile> series;
  std::optional<Trajectory> trajectory;
  if (resumed) {
    Checkpoint& c = *resumed;
    if (c.threads != hostConcurrency() || c.backend != backendName())
      std::cerr << fmt::format(
          "warning: the checkpoint was written with {} {} threads, this run uses {} {}: it "
          "continues, but not bit-identically\n",
          c.threads, c.backend, hostConcurrency(), backendName());
    simHolder.emplace(params, configurationOf(c.sim));
    simHolder->restore(c.sim);
    st = c.run;
    // Drop what was written after the checkpoint: rows and frames follow on without gaps or
    // duplicates.
    series.emplace(SeriesFile::resume(seriesPath, st.seriesBytes, checkpoint));
    if (fs::exists(trajectoryPath)) {
      try {
        trajectory.emplace(Trajectory::resume(trajectoryPath.string(), st.frames));
      } catch (const std::exception& e) {
        // HDF5 is not safe against a kill: a write cut off (SIGKILL, power loss) can leave a
        // chunk that no longer inflates. The series and checkpoint are whole; the damaged file
        // is kept beside a new trajectory, which starts at the checkpoint.
        const fs::path aside = setAside(trajectoryPath);
        std::cerr << fmt::format(
            "warning: {} cannot be continued ({}); kept as {}. A new trajectory starts at strain "
            "{:.4f} (its frame 0 is series row {})\n",
            trajectoryPath.string(), e.what(), aside.string(), simHolder->strain(), st.frames);
        trajectory.emplace(
            Trajectory::create(trajectoryPath.string(), simHolder->state().radius, toToml(params)));
      }
    } else {
      // A run carried to another machine with only its small files (series, checkpoint): the
      // series goes on whole, the trajectory starts again here.
      std::cerr << fmt::format(
          "warning: {} is missing: a new trajectory starts at strain {:.4f} (its frame 0 is "
          "series row {})\n",
          trajectoryPath.string(), simHolder->strain(), st.frames);
      trajectory.emplace(
          Trajectory::create(trajectoryPath.string(), simHolder->state().radius, toToml(params)));
    }
  } else {
    simHolder.emplace(params, initialConfiguration(params.system));
    st.startStrain = simHolder->strain();
    st.nextOutput = st.startStrain + params.run.output_strain;
    st.nextCheckpoint = st.startStrain + params.run.checkpoint_strain;
    series.emplace(SeriesFile::create(seriesPath));
    st.seriesBytes = series->bytes();
    trajectory.emplace(
        Trajectory::create(trajectoryPath.string(), simHolder->state().radius, toToml(params)));
  }
  Simulation& sim = *simHolder;

  // Non-rattlers need d + 1 = 4 contacts without friction, 2 with (docs/model.md §Observables).
  const int rattlerThreshold = params.run.rattler_threshold > 0
                                   ? static_cast<int>(params.run.rattler_threshold)
                                   : (params.physics.frictional() ? 2 : 4);
  const double unitTime = sim.rateUnit();  // reported time = internal time × rate unit
  // A run not steady at run.strain goes on to run.strain_max, judged again at every
  // checkpoint_strain after run.strain. The checks sit on that grid, whatever strain a restart
  // starts from, so an extended run and its restarts stop at the same strain.
  const double plannedEnd = st.startStrain + params.run.strain;
  const double maxEnd = st.startStrain + std::max(params.run.strain_max, params.run.strain);
  const double checkEvery = params.run.checkpoint_strain;
  double endStrain = plannedEnd;
  if (sim.strain() > plannedEnd + 0.01 * checkEvery)
    endStrain = std::min(
        maxEnd,
        plannedEnd + checkEvery * std::ceil((sim.strain() - plannedEnd) / checkEvery - 0.01));
  // "auto": every row is a sample; the summary picks the transient from them.
  const bool autoTransient = params.run.transientAuto();
  const double transientEnd = st.startStrain + (autoTransient ? 0.0 : params.run.transient_strain);
  // Stress control: an interval that a suspension at the jamming viscosity would need longer
  // for ends by time; if its rate is that low, the run is shear-jammed and stops.
  const double jamTime = sim.stressControlled() ? params.run.output_strain / sim.jamRate() : 1e300;
  auto saveCheckpoint = [&] {
    Checkpoint c;
    c.input = toToml(params);
    c.sim = sim.state();
    c.run = st;
    c.run.wallSeconds = st.wallSeconds + elapsed();
    c.threads = hostConcurrency();
    c.backend = backendName();
    writeCheckpoint(checkpointPath.string(), c);
    trajectory->writeXdmf();
  };

  Progress progress(endStrain - st.startStrain);
  // At endStrain: true (and a later endStrain) when the run is to go on because it is not steady.
  auto extend = [&] {
    if (st.jammed || endStrain >= maxEnd - 1e-12) return false;
    const RunSummary now = summarize(sim, st, params, 0);
    if (now.steady) return false;
    endStrain = std::min(maxEnd, endStrain + checkEvery);
    progress.setTotal(endStrain - st.startStrain);
    std::cerr << fmt::format("not steady at strain {:.4f} ({}): going on to {:.4f}\n", sim.strain(),
                             now.steadyReason, endStrain);
    return true;
  };
  SignalGuard signals;
  try {
    while (!st.jammed && (sim.strain() < endStrain - 1e-12 || extend())) {
      if (g_signal) {
        saveCheckpoint();
        progress.done();
        const int s = g_signal;
        throw Interrupted(fmt::format("{} at strain {:.4f} (step {}): checkpoint written to {}",
                                      s == SIGINT ? "SIGINT" : "SIGTERM", sim.strain(), sim.steps(),
                                      checkpointPath.string()),
                          s, checkpointPath.string());
      }
      const StepInfo info = sim.step();
      st.interval.add(info);
      st.total.add(info);
      if (sim.strain() > transientEnd) st.steady.add(info);
      const bool byStrain =
          sim.strain() >= st.nextOutput - 1e-12 || sim.strain() >= endStrain - 1e-12;
      if (!byStrain && st.interval.time < jamTime) continue;
      const Interval& iv = st.interval;
      if (!byStrain) st.jammed = std::fabs(iv.rate()) < sim.jamRate();
      const StressReport s = iv.mean();
      const Sym3 t = s.total();
      const double etaR = sim.relativeViscosity(t, iv.rate());
      // Rate control: a row beyond the jamming viscosity means the network no longer flows
      // (k_n climbs and dt shrinks without end); stop like a stress-controlled run.
      if (!sim.stressControlled() && etaR > params.shear.jam_viscosity) st.jammed = 1;
      const ContactNetwork net = sim.network(rattlerThreshold);
      const ContactCensus census = sim.census();
      const double N1 = t.xx - t.yy, N2 = t.yy - t.zz, P = -(t.xx + t.yy + t.zz) / 3;
      const double perParticle = 2.0 * net.contacts / sim.configuration().radius.extent(0);
      SeriesRow row;
      row.strain = sim.strain(), row.time = sim.time() * unitTime;
      row.shearRate = iv.rate() / sim.rateUnit(), row.etaR = etaR;
      row.N1 = N1, row.N2 = N2, row.pressure = P, row.Z = net.Z;
      row.contactsPerParticle = perParticle, row.frictionalFraction = census.frictionalFraction();
      row.stickingFraction = census.share(census.sticking);
      row.rollingCappedFraction = census.share(census.rollingCapped);
      row.maxOverlap = iv.maxOverlap, row.dt = iv.time / iv.steps * unitTime;
      row.cgIterations = static_cast<double>(iv.cgIterations) / iv.steps;
      row.kn = sim.kn() / sim.rateUnit(), row.stress = s;
      series->write(row);
      st.seriesBytes = series->bytes();
      const View2<double> vbar = meanNonaffineVelocity(sim, iv.time);
      if (sim.strain() > transientEnd) addCorrelationSample(sim, vbar, st, autoTransient);
      sim.clearDisplacement();
      Frame frame = Frame::capture(sim);
      frame.meanNonaffineVelocity = rowMajor(vbar);
      frame.shearRate = iv.rate() / sim.rateUnit();
      frame.etaR = etaR, frame.N1 = N1, frame.N2 = N2, frame.pressure = P, frame.Z = net.Z;
      frame.stress = s;
      trajectory->write(frame);
      st.frames = trajectory->frames();
      if (sim.strain() > transientEnd) {
        Samples& m = st.samples;
        m.time.push_back(iv.time), m.eta.push_back(etaR), m.rate.push_back(iv.rate());
        m.n1.push_back(N1), m.n2.push_back(N2), m.pressure.push_back(P), m.z.push_back(net.Z);
        m.frictional.push_back(census.frictionalFraction());
        m.sticking.push_back(census.share(census.sticking));
        m.rolling.push_back(census.share(census.rollingCapped));
        m.strain.push_back(sim.strain());
        m.addParts(s);
      }
      progress.update(sim.strain() - st.startStrain, etaR, st.wallSeconds + elapsed());
      st.interval = Interval{};
      if (byStrain) st.nextOutput += params.run.output_strain;
      if (sim.strain() >= st.nextCheckpoint - 1e-12) {
        saveCheckpoint();
        while (st.nextCheckpoint <= sim.strain() + 1e-12)
          st.nextCheckpoint += params.run.checkpoint_strain;
      }
    }
  } catch (const SimulationError& e) {
    // A blown-up run: the diagnostic, and the state it reached for a post-mortem (not over the
    // last good checkpoint).
    progress.done();
    writeFileAtomically(fs::path(dir) / "error.txt", std::string(e.what()) + "\n");
    Checkpoint c;
    c.input = toToml(params), c.sim = sim.state(), c.run = st;
    c.threads = hostConcurrency(), c.backend = backendName();
    writeCheckpoint((fs::path(dir) / "failed.h5").string(), c);
    throw;
  }
  progress.done();
  if (st.jammed)
    std::cerr << fmt::format("shear-jammed at strain {:.4f}: eta_r > shear.jam_viscosity = {:g}\n",
                             sim.strain(), params.shear.jam_viscosity);
  saveCheckpoint();  // the final state: `--restart` with a larger run.strain extends the run
  const RunSummary r = summarize(sim, st, params, st.wallSeconds + elapsed());
  if (!r.correlationCounts.empty())
    writeCorrelationTable((fs::path(dir) / "correlation.csv").string(), r.correlationSums,
                          r.correlationCounts, kCorrelationBin, sim.box().Lz);
  writeFileAtomically(fs::path(dir) / "summary.json", summaryJson(params, r, rattlerThreshold));
  return r;
}

}  // namespace shearjam
