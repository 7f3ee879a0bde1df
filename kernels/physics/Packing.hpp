// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Packing.hpp
/// One relaxation sweep of soft spheres (harmonic overlap energy): each particle moves by half
/// its summed overlaps along r̂_ij, capped, so that a few hundred sweeps remove every overlap.
#include "neighbors/PairGeometry.hpp"

namespace shearjam {

/// Moves every particle out of its overlaps; returns the largest overlap before the move.
inline double relaxOverlaps(const Box& box, const Positions& x, const NeighborList& list,
                            const PairGeometries& geom, double maxStep, const Positions& moved) {
  const int N = static_cast<int>(x.extent(0));
  auto offsets = list.offsets;
  double worst = 0;
  Kokkos::parallel_reduce(
      "Packing::relax", RangePolicy(0, N),
      KOKKOS_LAMBDA(const int i, double& w) {
        Vec3 push;
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const PairGeometry& g = geom(k);
          if (g.h < 0) {
            push += (-0.5 * g.h) * (-g.d);  // half the overlap, away from j
            w = math::max(w, -g.h);
          }
        }
        const double len = norm(push);
        if (len > maxStep) push = push * (maxStep / len);
        moved(i, 0) = push.x, moved(i, 1) = push.y, moved(i, 2) = push.z;
      },
      Kokkos::Max<double>(worst));
  Kokkos::parallel_for(
      "Packing::move", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
        const Vec3 r =
            box.wrap(Vec3{x(i, 0) + moved(i, 0), x(i, 1) + moved(i, 1), x(i, 2) + moved(i, 2)});
        x(i, 0) = r.x, x(i, 1) = r.y, x(i, 2) = r.z;
      });
  return worst;
}

}  // namespace shearjam
