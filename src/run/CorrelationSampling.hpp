// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file CorrelationSampling.hpp
/// The samples of c(r), the non-affine velocity correlation (docs/model.md §Observables): each
/// interval's mean non-affine velocities, their pair sums binned in r, added into the run's.
#include <cstddef>

#include "core/Box.hpp"
#include "core/Spaces.hpp"

namespace shearjam {

class Simulation;
struct RunState;

constexpr double kCorrelationBin = 0.25;  ///< bin width of c(r) [a]

/// Mean non-affine velocities of the interval (N × 3, reported units), from the displacement.
View2<double> meanNonaffineVelocity(const Simulation& sim, double interval);

/// Bins of c(r): out to half the box's shortest side.
std::size_t correlationBins(const Box& b);

/// Adds one sample of the pair sums of c(r) into the run's bins; `perRow` (transient "auto")
/// appends it as a row of its own instead, to be summed once the transient is known.
void addCorrelationSample(const Simulation& sim, const View2<double>& v, RunState& st, bool perRow);

}  // namespace shearjam
