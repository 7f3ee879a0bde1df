// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file StiffnessAdapter.hpp
/// physics.kn = "auto": the normal stiffness follows the overlaps, so that the largest overlap
/// stays near physics.overlap_target (docs/model.md §Contacts). Host logic only: the engine
/// reports each step's largest overlap and applies the stiffness this returns.
#include "config/Params.hpp"

namespace shearjam {

class StiffnessAdapter {
 public:
  /// `floor`: the softest k_n it may reach [internal]; `strain`: the run's strain now.
  StiffnessAdapter(const Params& params, double floor, double strain);

  /// After a step ending at `strain` with largest overlap `overlap` [a], under stiffness `kn`:
  /// the stiffness to go on with (kn itself when nothing changes). Every tenth of an output
  /// interval, from the largest overlap of that window: above the target stiffen by the excess
  /// (at most ×2; in a flowing suspension the forces do not depend on k_n, so overlap ∝ 1/k_n);
  /// below half the target soften by 10% (slowly: a network still building up would otherwise
  /// be softened into deep overlaps), never below the floor, and with kn_softening "transient"
  /// only before the averaged window; no contacts, no change. kn fixed: always kn.
  double next(double kn, double overlap, double strain);

  double floor() const { return floor_; }

  /// What it carries between steps (for checkpoints).
  struct Window {
    double start = 0;         ///< the strain at the last adaptation
    double overlap = -1e300;  ///< the largest overlap since then
  };
  const Window& window() const { return window_; }
  void setWindow(const Window& w) { window_ = w; }

 private:
  bool adaptive_, softensAlways_;
  double target_, interval_, transientEnd_, floor_;
  Window window_;
};

}  // namespace shearjam
