// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file RunState.hpp
/// The bookkeeping of a run between steps (running sums, steady-state samples, output schedule),
/// kept apart from the loop so that a checkpoint can store it and a restart carry on with it.
#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <type_traits>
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
  /// The columns of a stress part a checkpoint lacks while it has the first part's (a pair term
  /// added since it was written, whose run had none of that stress): zeros, row for row.
  void zeroMissingParts() {
    for (auto& column : parts)
      if (column.empty() && parts[0].size() == time.size()) column.assign(time.size(), 0.0);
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

  /// Every column of `s` (Samples, const or not) with its name, in a fixed order (checkpoints
  /// store them by these names).
  template <class S, class F>
  static void forEach(S& s, F&& f) {
    f("time", s.time), f("eta_r", s.eta), f("shear_rate", s.rate), f("N1", s.n1), f("N2", s.n2);
    f("pressure", s.pressure), f("Z", s.z), f("frictional_fraction", s.frictional);
    f("sticking_fraction", s.sticking), f("rolling_capped_fraction", s.rolling);
    f("strain", s.strain);
    static const auto names = [] {  // hydro_xx, ..., contact_yz
      std::array<std::string, 6 * kStressParts> n;
      for (int k = 0; k < kStressParts; ++k)
        for (int q = 0; q < 6; ++q)
          n[6 * k + q] = std::string(kStressPartNames[k]) + "_" + kSym3Components[q];
      return n;
    }();
    for (int k = 0; k < 6 * kStressParts; ++k) f(names[k].c_str(), s.parts[k]);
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

/// An Interval's datasets in `group`: its stress parts by name (kStressPartNames), each
/// optional, so that a checkpoint from before a new pair term reads with that part at zero.
template <class I, class F>
void forEachDataset(const std::string& group, I& v, F&& f) {
  f(DatasetName{group, "time"}, v.time), f(DatasetName{group, "strain"}, v.strain);
  f(DatasetName{group, "max_overlap"}, v.maxOverlap), f(DatasetName{group, "steps"}, v.steps);
  f(DatasetName{group, "cg_iterations"}, v.cgIterations);
  for (int p = 0; p < kStressParts; ++p)
    f(DatasetName{group, std::string("stress_") + kStressPartNames[p], 1, true}, v.part[p]);
}

/// Every variable of a RunState (const or not) as a named dataset (as forEachDataset of a
/// SimulationState); value types as there, and Sym3 (six values: xx, yy, zz, xy, xz, yz).
template <class R, class F>
std::enable_if_t<std::is_same_v<std::decay_t<R>, RunState>> forEachDataset(R& r, F&& f) {
  forEachDataset("total", r.total, f);
  forEachDataset("steady", r.steady, f);
  forEachDataset("interval", r.interval, f);
  f(DatasetName{"schedule", "start_strain"}, r.startStrain);
  f(DatasetName{"schedule", "next_output"}, r.nextOutput);
  f(DatasetName{"schedule", "next_checkpoint"}, r.nextCheckpoint);
  f(DatasetName{"schedule", "wall_seconds"}, r.wallSeconds);
  f(DatasetName{"schedule", "series_bytes"}, r.seriesBytes);
  f(DatasetName{"schedule", "frames"}, r.frames);
  f(DatasetName{"flow", "jammed"}, r.jammed);
  f(DatasetName{"correlation", "sums"}, r.correlationSums);
  f(DatasetName{"correlation", "counts"}, r.correlationCounts);
  // Older checkpoints lack the rows' strain and stress parts.
  Samples::forEach(r.samples, [&](const char* name, auto& column) {
    f(DatasetName{"samples", name, 1, true}, column);
  });
}

}  // namespace shearjam
