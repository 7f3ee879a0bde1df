#include "sim/Run.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include "sim/Simulation.hpp"
#include "sim/Statistics.hpp"

namespace shearjam {
namespace fs = std::filesystem;

namespace {

/// dt-weighted sums over one output interval (internal units: strain = ∫γ̇ dt).
struct Interval {
  double time = 0, strain = 0, maxOverlap = -1e300;
  long steps = 0, cgIterations = 0;
  Sym3 hydro, repulsion, contact;

  void add(const StepInfo& s) {
    time += s.dt;
    strain += s.rate * s.dt;
    ++steps;
    cgIterations += s.cgIterations;
    maxOverlap = std::max(maxOverlap, s.maxOverlap);
    hydro += s.stress.hydro * s.dt;
    repulsion += s.stress.repulsion * s.dt;
    contact += s.stress.contact * s.dt;
  }
  double rate() const { return strain / time; }
  StressReport mean() const {
    return {hydro * (1 / time), repulsion * (1 / time), contact * (1 / time)};
  }
};

void writeAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", tmp.string()));
  }
  fs::rename(tmp, path);
}

std::string sym(const Sym3& s) {
  return fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}", s.xx, s.yy, s.zz, s.xy,
                     s.xz, s.yz);
}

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

 private:
  double total_, last_ = -1e9;
  bool tty_;
};

/// The steady-state samples, one per output interval after the transient (weights: its time).
struct Samples {
  std::vector<double> time, eta, rate, n1, n2, pressure, z, frictional, sticking, rolling;
};

std::string summaryJson(const Params& params, Simulation& sim, const Samples& s,
                        const Interval& steady, const RunSummary& r, int rattlerThreshold) {
  const MeanError mEta = blockAverage(s.eta, s.time), mRate = blockAverage(s.rate, s.time),
                  mN1 = blockAverage(s.n1, s.time), mN2 = blockAverage(s.n2, s.time),
                  mP = blockAverage(s.pressure, s.time), mZ = blockAverage(s.z, s.time),
                  mF = blockAverage(s.frictional, s.time), mS = blockAverage(s.sticking, s.time),
                  mR = blockAverage(s.rolling, s.time);
  // Stress control: the error of η_r = σ/(η0⟨γ̇⟩) is that of ⟨γ̇⟩; rate control: that of σ.
  const MeanError& mErr = sim.stressControlled() ? mRate : mEta;
  const StressReport parts = steady.time > 0 ? steady.mean() : StressReport{};
  const bool pa = params.physics.F0 > 0;
  const std::string stressUnit = pa ? "sigma0 = F0/(6 pi a^2)" : "eta0*gammadot";
  const double sigma = sim.shearStress(parts.total(), steady.time > 0 ? steady.rate() : 0);
  std::string t = "{\n";
  auto field = [&](const char* name, double v) {
    t += fmt::format("  \"{}\": {:.10g},\n", name, v);
  };
  t += fmt::format("  \"control\": \"{}\",\n  \"jammed\": {},\n", params.shear.control,
                   r.jammed ? "true" : "false");
  field("eta_r", r.eta_r);
  field("eta_r_err", r.eta_r_err);
  t += fmt::format("  \"eta_r_block_size\": {},\n  \"eta_r_err_converged\": {},\n", mErr.blockSize,
                   mErr.plateau ? "true" : "false");
  field("shear_rate", r.shearRate);
  field("shear_rate_err", r.shearRateErr);
  field("shear_stress", sigma);
  field("N1", mN1.mean), field("N1_err", mN1.error), field("N2", mN2.mean);
  field("N2_err", mN2.error), field("pressure", mP.mean), field("pressure_err", mP.error);
  t += fmt::format("  \"stress_unit\": \"{}\",\n  \"rate_unit\": \"{}\",\n", stressUnit,
                   pa ? "gammadot0 = F0/(6 pi eta0 a^2)" : "the imposed rate");
  if (params.units.given()) {
    const double s0 = params.units.sigma0_Pa(), g0 = params.units.rate0_per_s();
    field("sigma0_Pa", s0), field("gammadot0_per_s", g0);
    field("shear_stress_Pa", sigma * s0), field("shear_rate_per_s", r.shearRate * g0);
  }
  field("Z", mZ.mean), field("Z_err", mZ.error);
  t += fmt::format("  \"rattler_threshold\": {},\n", rattlerThreshold);
  field("frictional_fraction", mF.mean), field("frictional_fraction_err", mF.error);
  field("sticking_fraction", mS.mean), field("rolling_capped_fraction", mR.mean);
  field("sigma_xy_hydro", parts.hydro.xy), field("sigma_xy_repulsion", parts.repulsion.xy);
  field("sigma_xy_contact", parts.contact.xy);
  t += fmt::format(
      "  \"stress_hydro\": [{}],\n  \"stress_repulsion\": [{}],\n"
      "  \"stress_contact\": [{}],\n  \"stress_components\": "
      "\"xx,yy,zz,xy,xz,yz (particle parts)\",\n",
      sym(parts.hydro), sym(parts.repulsion), sym(parts.contact));
  field("max_overlap", r.maxOverlap), field("kn", sim.kn() / sim.rateUnit());
  field("strain", sim.strain()), field("strain_averaged", r.strainAveraged);
  t += fmt::format("  \"samples\": {},\n  \"steps\": {},\n", mEta.samples, r.steps);
  field("wall_seconds", r.wallSeconds), field("cg_iterations_mean", r.cgIterationsMean);
  t += fmt::format("  \"threads\": {},\n  \"input\": {}\n}}\n", hostConcurrency(), toJson(params));
  return t;
}

}  // namespace

RunSummary runSimulation(const Params& params, const std::string& dir) {
  const auto wallStart = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  };
  fs::create_directories(dir);
  Configuration config = params.system.configuration.empty()
                             ? generatePacking(params.system)
                             : readLfDemConfiguration(params.system.configuration);
  Simulation sim(params, std::move(config));
  // Non-rattlers need d + 1 = 4 contacts without friction, 2 with (MODEL.md §Observables).
  const int rattlerThreshold = params.run.rattler_threshold > 0
                                   ? static_cast<int>(params.run.rattler_threshold)
                                   : (params.physics.frictional() ? 2 : 4);
  const double unitTime = sim.rateUnit();  // reported time = internal time × rate unit

  std::ofstream series(fs::path(dir) / "series.csv");
  series << "strain,time,shear_rate,eta_r,N1,N2,pressure,Z,contacts_per_particle,"
            "frictional_fraction,sticking_fraction,rolling_capped_fraction,max_overlap,dt,"
            "cg_iterations,kn,"
            "hydro_xx,hydro_yy,hydro_zz,hydro_xy,hydro_xz,hydro_yz,"
            "repulsion_xx,repulsion_yy,repulsion_zz,repulsion_xy,repulsion_xz,repulsion_yz,"
            "contact_xx,contact_yy,contact_zz,contact_xy,contact_xz,contact_yz\n";
  series.flush();

  Samples samples;
  Interval total, steady, interval;
  Progress progress(params.run.strain);
  double nextOutput = sim.strain() + params.run.output_strain;
  const double endStrain = sim.strain() + params.run.strain;
  const double transientEnd = sim.strain() + params.run.transient_strain;
  // Stress control: an interval that a suspension at the jamming viscosity would need longer
  // for ends by time; if its rate is that low, the run is shear-jammed and stops.
  const double jamTime = sim.stressControlled() ? params.run.output_strain / sim.jamRate() : 1e300;
  bool jammed = false;
  try {
    while (sim.strain() < endStrain - 1e-12 && !jammed) {
      const StepInfo info = sim.step();
      interval.add(info);
      total.add(info);
      if (sim.strain() > transientEnd) steady.add(info);
      const bool byStrain = sim.strain() >= nextOutput - 1e-12 || sim.strain() >= endStrain - 1e-12;
      if (!byStrain && interval.time < jamTime) continue;
      if (!byStrain) jammed = std::fabs(interval.rate()) < sim.jamRate();
      const StressReport s = interval.mean();
      const Sym3 t = s.total();
      const double etaR = sim.relativeViscosity(t, interval.rate());
      const ContactNetwork net = sim.network(rattlerThreshold);
      const ContactCensus census = sim.census();
      const double N1 = t.xx - t.yy, N2 = t.yy - t.zz, P = -(t.xx + t.yy + t.zz) / 3;
      const double perParticle = 2.0 * net.contacts / sim.configuration().radius.extent(0);
      series << fmt::format(
                    "{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.6g},{:.6g},{:.6g},{:.6g},"
                    "{:.6g},{:.6g},{:.4g},{:.6g},{:.6g},",
                    sim.strain(), sim.time() * unitTime, interval.rate() / sim.rateUnit(), etaR, N1,
                    N2, P, net.Z, perParticle, census.frictionalFraction(),
                    census.share(census.sticking), census.share(census.rollingCapped),
                    interval.maxOverlap, interval.time / interval.steps * unitTime,
                    static_cast<double>(interval.cgIterations) / interval.steps,
                    sim.kn() / sim.rateUnit())
             << sym(s.hydro) << ',' << sym(s.repulsion) << ',' << sym(s.contact) << '\n';
      series.flush();
      if (sim.strain() > transientEnd) {
        samples.time.push_back(interval.time), samples.eta.push_back(etaR);
        samples.rate.push_back(interval.rate()), samples.n1.push_back(N1);
        samples.n2.push_back(N2), samples.pressure.push_back(P), samples.z.push_back(net.Z);
        samples.frictional.push_back(census.frictionalFraction());
        samples.sticking.push_back(census.share(census.sticking));
        samples.rolling.push_back(census.share(census.rollingCapped));
      }
      progress.update(sim.strain() - (endStrain - params.run.strain), etaR, elapsed());
      interval = Interval{};
      if (byStrain) nextOutput += params.run.output_strain;
    }
  } catch (const SimulationError& e) {
    progress.done();
    writeAtomically(fs::path(dir) / "error.txt", std::string(e.what()) + "\n");
    throw;
  }
  progress.done();
  if (jammed)
    std::cerr << fmt::format("shear-jammed at strain {:.4f}: eta_r > shear.jam_viscosity = {:g}\n",
                             sim.strain(), params.shear.jam_viscosity);

  RunSummary r;
  // η_r = σ/(η0⟨γ̇⟩) over the averaging window (the time-weighted mean of the rows).
  const Interval& window = steady.time > 0 ? steady : total;
  r.eta_r = sim.relativeViscosity(window.mean().total(), window.rate());
  r.shearRate = window.rate() / sim.rateUnit();
  r.jammed = jammed;
  const MeanError mEta = blockAverage(samples.eta, samples.time);
  const MeanError mRate = blockAverage(samples.rate, samples.time);
  r.shearRateErr = mRate.error / sim.rateUnit();
  r.eta_r_err = sim.stressControlled() ? std::fabs(r.eta_r) * mRate.error / std::fabs(mRate.mean)
                                       : mEta.error;
  r.N1 = blockAverage(samples.n1, samples.time).mean;
  r.N2 = blockAverage(samples.n2, samples.time).mean;
  r.pressure = blockAverage(samples.pressure, samples.time).mean;
  r.Z = blockAverage(samples.z, samples.time).mean;
  r.frictionalFraction = blockAverage(samples.frictional, samples.time).mean;
  r.strainAveraged = steady.strain;
  r.steps = sim.steps();
  r.wallSeconds = elapsed();
  r.cgIterationsMean = total.steps ? static_cast<double>(total.cgIterations) / total.steps : 0;
  r.maxOverlap = total.maxOverlap;
  writeAtomically(fs::path(dir) / "summary.json",
                  summaryJson(params, sim, samples, steady, r, rattlerThreshold));
  return r;
}

}  // namespace shearjam
