// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file RunState.hpp
/// The bookkeeping of a run between steps (running sums, steady-state samples, output schedule),
/// kept apart from the loop so that a checkpoint can store it and a restart carry on with it.
#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "sim/Simulation.hpp"

namespace shearjam {

/// dt-weighted sums over a stretch of steps (internal units: strain = ∫γ̇ dt).
struct Interval {
  double time = 0, strain = 0, maxOverlap = -1e300;
  long steps = 0, cgIterations = 0;
  Sym3 part[kStressParts];  ///< ∫ stress dt by part

  void add(const StepInfo& s) {
    time += s.dt;
    strain += s.rate * s.dt;
    ++steps;
    cgIterations += s.cgIterations;
    maxOverlap = std::max(maxOverlap, s.maxOverlap);
    for (int p = 0; p < kStressParts; ++p) part[p] += s.stress.part[p] * s.dt;
  }
  double rate() const { return strain / time; }
  StressReport mean() const {
    StressReport r;
    for (int p = 0; p < kStressParts; ++p) r.part[p] = part[p] * (1 / time);
    return r;
  }
};

/// The samples, one per output interval after the transient (weights: its time); with
/// run.transient_strain = "auto", one per output interval from the start.
struct Samples {
  std::vector<double> time, eta, rate, n1, n2, pressure, z, frictional, sticking, rolling;
  std::vector<double> strain;  ///< the strain at the interval's end
  /// The interval's mean stress by part × xx, yy, zz, xy, xz, yz (to rebuild the averaging
  /// window's sums from any row on).
  std::array<std::vector<double>, 6 * kStressParts> parts;

  void addParts(const StressReport& s) {
    for (int k = 0; k < kStressParts; ++k) {
      const Sym3& p = s.part[k];
      const double c[6] = {p.xx, p.yy, p.zz, p.xy, p.xz, p.yz};
      for (int q = 0; q < 6; ++q) parts[6 * k + q].push_back(c[q]);
    }
  }
  /// The window from row `from` on as one Interval (strain and stress sums, time-weighted).
  Interval windowFrom(std::size_t from) const {
    Interval w;
    for (std::size_t i = from; i < time.size(); ++i) {
      w.time += time[i], w.strain += rate[i] * time[i];
      for (int k = 0; k < kStressParts; ++k)
        w.part[k] += Sym3{parts[6 * k][i],     parts[6 * k + 1][i], parts[6 * k + 2][i],
                          parts[6 * k + 3][i], parts[6 * k + 4][i], parts[6 * k + 5][i]} *
                     time[i];
    }
    return w;
  }

  /// Every column with its name, in a fixed order (checkpoints store them by these names).
  template <class F>
  void forEach(F&& f) {
    f("time", time), f("eta_r", eta), f("shear_rate", rate), f("N1", n1), f("N2", n2);
    f("pressure", pressure), f("Z", z), f("frictional_fraction", frictional);
    f("sticking_fraction", sticking), f("rolling_capped_fraction", rolling);
    f("strain", strain);
    static const auto names = [] {  // hydro_xx, ..., contact_yz
      std::array<std::string, 6 * kStressParts> n;
      for (int k = 0; k < kStressParts; ++k)
        for (int q = 0; q < 6; ++q)
          n[6 * k + q] = std::string(kStressPartNames[k]) + "_" + kSym3Components[q];
      return n;
    }();
    for (int k = 0; k < 6 * kStressParts; ++k) f(names[k].c_str(), parts[k]);
  }
};

struct RunState {
  Interval total, steady, interval;  ///< whole run, after the transient, current output interval
  Samples samples;
  double startStrain = 0;     ///< strain at the start of the run (run.strain counts from here)
  double nextOutput = 0;      ///< strain of the next series row / trajectory frame
  double nextCheckpoint = 0;  ///< strain of the next periodic checkpoint
  long seriesBytes = 0;       ///< length of series.csv at this state
  long frames = 0;            ///< trajectory frames at this state
  double wallSeconds = 0;     ///< wall time of the sessions before this one
  /// Velocity correlation pair sums and counts per bin, summed over the steady-state rows.
  std::vector<double> correlationSums, correlationCounts;
  int jammed = 0;
};

}  // namespace shearjam
