// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file StepKernels.hpp
/// The position advance of a step, shared by the step itself and by the redo diagnosis (which
/// must see the same end-of-step geometry as the step would have made).
#include "core/Box.hpp"
#include "core/GeneralizedVector.hpp"
#include "neighbors/NeighborList.hpp"

namespace shearjam {

/// x = x0 advanced by dt with non-affine W and u∞ = γ̇ y e_x, wrapped into `after`.
/// Exact for constant W: x += (W_x + γ̇(y + W_y dt/2)) dt.
inline void advancePositions(const Box& after, const Positions& x0, const View2<double>& W,
                             double rate, double dt, const Positions& x) {
  Kokkos::parallel_for(
      "Simulation::advance", RangePolicy(0, static_cast<int>(x.extent(0))),
      KOKKOS_LAMBDA(const int i) {
        const Vec3 w = load3(W, 6 * i, 0);
        const Vec3 r{x0(i, 0) + (w.x + rate * (x0(i, 1) + 0.5 * w.y * dt)) * dt,
                     x0(i, 1) + w.y * dt, x0(i, 2) + w.z * dt};
        const Vec3 wrapped = after.wrap(r);
        x(i, 0) = wrapped.x, x(i, 1) = wrapped.y, x(i, 2) = wrapped.z;
      });
}

}  // namespace shearjam
