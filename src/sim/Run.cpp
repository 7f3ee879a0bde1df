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

/// dt-weighted sums over one output interval.
struct Interval {
  double time = 0, strain = 0, maxOverlap = -1e300;
  long steps = 0, cgIterations = 0;
  Sym3 hydro, repulsion, contact;

  void add(const StepInfo& s, double rate) {
    time += s.dt;
    strain += rate * s.dt;
    ++steps;
    cgIterations += s.cgIterations;
    maxOverlap = std::max(maxOverlap, s.maxOverlap);
    hydro += s.stress.hydro * s.dt;
    repulsion += s.stress.repulsion * s.dt;
    contact += s.stress.contact * s.dt;
  }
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

std::string json(const MeanError& m) {
  return fmt::format("{:.10g}", m.mean);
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

  std::ofstream series(fs::path(dir) / "series.csv");
  series << "strain,time,shear_rate,eta_r,N1,N2,pressure,Z,contacts_per_particle,"
            "frictional_fraction,sticking_fraction,rolling_capped_fraction,max_overlap,dt,"
            "cg_iterations,kn,"
            "hydro_xx,hydro_yy,hydro_zz,hydro_xy,hydro_xz,hydro_yz,"
            "repulsion_xx,repulsion_yy,repulsion_zz,repulsion_xy,repulsion_xz,repulsion_yz,"
            "contact_xx,contact_yy,contact_zz,contact_xy,contact_xz,contact_yz\n";
  series.flush();

  std::vector<double> w, eta, n1, n2, pressure, zs, frictional, sticking, rolling;
  Interval total;
  Interval steady;
  Progress progress(params.run.strain);
  double nextOutput = sim.strain() + params.run.output_strain;
  const double endStrain = sim.strain() + params.run.strain;
  const double transientEnd = sim.strain() + params.run.transient_strain;
  Interval interval;
  try {
    while (sim.strain() < endStrain - 1e-12) {
      const StepInfo info = sim.step();
      interval.add(info, sim.rate());
      total.add(info, sim.rate());
      if (sim.strain() > transientEnd) steady.add(info, sim.rate());
      if (sim.strain() >= nextOutput - 1e-12 || sim.strain() >= endStrain - 1e-12) {
        const StressReport s = interval.mean();
        const Sym3 t = s.total();
        const double etaR = sim.relativeViscosity(t);
        const ContactNetwork net = sim.network(rattlerThreshold);
        const ContactCensus census = sim.census();
        const double N1 = t.xx - t.yy, N2 = t.yy - t.zz, P = -(t.xx + t.yy + t.zz) / 3;
        const double perParticle = 2.0 * net.contacts / sim.configuration().radius.extent(0);
        series
            << fmt::format(
                   "{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.6g},{:.6g},{:.6g},{:.6g},"
                   "{:.6g},{:.6g},{:.4g},{:.6g},{:.6g},",
                   sim.strain(), sim.time(), sim.rate(), etaR, N1, N2, P, net.Z, perParticle,
                   census.frictionalFraction(), census.share(census.sticking),
                   census.share(census.rollingCapped), interval.maxOverlap,
                   interval.time / interval.steps,
                   static_cast<double>(interval.cgIterations) / interval.steps, sim.kn())
            << sym(s.hydro) << ',' << sym(s.repulsion) << ',' << sym(s.contact) << '\n';
        series.flush();
        if (sim.strain() > transientEnd) {
          w.push_back(interval.strain), eta.push_back(etaR), n1.push_back(N1), n2.push_back(N2);
          pressure.push_back(P), zs.push_back(net.Z);
          frictional.push_back(census.frictionalFraction());
          sticking.push_back(census.share(census.sticking));
          rolling.push_back(census.share(census.rollingCapped));
        }
        sim.adaptStiffness(interval.maxOverlap);
        progress.update(sim.strain() - (endStrain - params.run.strain), etaR, elapsed());
        interval = Interval{};
        nextOutput += params.run.output_strain;
      }
    }
  } catch (const SimulationError& e) {
    progress.done();
    writeAtomically(fs::path(dir) / "error.txt", std::string(e.what()) + "\n");
    throw;
  }
  progress.done();

  const MeanError mEta = blockAverage(eta, w), mN1 = blockAverage(n1, w), mN2 = blockAverage(n2, w),
                  mP = blockAverage(pressure, w), mZ = blockAverage(zs, w),
                  mF = blockAverage(frictional, w), mS = blockAverage(sticking, w),
                  mR = blockAverage(rolling, w);
  RunSummary r;
  r.eta_r = mEta.mean;
  r.eta_r_err = mEta.error;
  r.N1 = mN1.mean, r.N2 = mN2.mean, r.pressure = mP.mean, r.Z = mZ.mean;
  r.frictionalFraction = mF.mean;
  r.strainAveraged = steady.strain;
  r.steps = sim.steps();
  r.wallSeconds = elapsed();
  r.cgIterationsMean = total.steps ? static_cast<double>(total.cgIterations) / total.steps : 0;
  r.maxOverlap = total.maxOverlap;
  const StressReport parts = steady.time > 0 ? steady.mean() : StressReport{};
  const std::string stressUnit = params.physics.F0 > 0 ? "sigma0 = F0/(6 pi a^2)" : "eta0*gammadot";
  std::string text = "{\n";
  text += fmt::format(
      "  \"eta_r\": {:.10g},\n  \"eta_r_err\": {:.10g},\n  \"eta_r_block_size\": {},\n"
      "  \"eta_r_err_converged\": {},\n",
      mEta.mean, mEta.error, mEta.blockSize, mEta.plateau ? "true" : "false");
  text +=
      fmt::format("  \"N1\": {},\n  \"N1_err\": {:.10g},\n  \"N2\": {},\n  \"N2_err\": {:.10g},\n",
                  json(mN1), mN1.error, json(mN2), mN2.error);
  text += fmt::format("  \"pressure\": {},\n  \"pressure_err\": {:.10g},\n", json(mP), mP.error);
  text += fmt::format("  \"stress_unit\": \"{}\",\n  \"shear_rate\": {:.10g},\n", stressUnit,
                      sim.rate());
  text += fmt::format("  \"Z\": {},\n  \"Z_err\": {:.10g},\n  \"rattler_threshold\": {},\n",
                      json(mZ), mZ.error, rattlerThreshold);
  text += fmt::format(
      "  \"frictional_fraction\": {},\n  \"frictional_fraction_err\": {:.10g},\n"
      "  \"sticking_fraction\": {},\n  \"rolling_capped_fraction\": {},\n",
      json(mF), mF.error, json(mS), json(mR));
  text += fmt::format(
      "  \"sigma_xy_hydro\": {:.10g},\n  \"sigma_xy_repulsion\": {:.10g},\n  \"sigma_xy_contact\": "
      "{:.10g},\n",
      parts.hydro.xy, parts.repulsion.xy, parts.contact.xy);
  text += fmt::format("  \"max_overlap\": {:.6g},\n  \"kn\": {:.6g},\n", r.maxOverlap, sim.kn());
  text +=
      fmt::format("  \"strain\": {:.10g},\n  \"strain_averaged\": {:.10g},\n  \"samples\": {},\n",
                  sim.strain(), r.strainAveraged, mEta.samples);
  text += fmt::format(
      "  \"steps\": {},\n  \"wall_seconds\": {:.4f},\n  \"cg_iterations_mean\": {:.4f},\n", r.steps,
      r.wallSeconds, r.cgIterationsMean);
  text +=
      fmt::format("  \"threads\": {},\n  \"input\": {}\n}}\n", hostConcurrency(), toJson(params));
  writeAtomically(fs::path(dir) / "summary.json", text);
  return r;
}

}  // namespace shearjam
