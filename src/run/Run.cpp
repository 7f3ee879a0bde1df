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
#include <vector>

#include "io/Checkpoint.hpp"
#include "io/CorrelationTable.hpp"
#include "io/LfdemFile.hpp"
#include "io/SeriesFile.hpp"
#include "io/TextFile.hpp"
#include "io/Trajectory.hpp"
#include "run/CorrelationSampling.hpp"
#include "run/Restart.hpp"
#include "sim/HostCopy.hpp"
#include "sim/RunState.hpp"
#include "sim/Simulation.hpp"
#include "sim/Statistics.hpp"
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
