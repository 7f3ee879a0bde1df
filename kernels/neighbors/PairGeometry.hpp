// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file PairGeometry.hpp
/// Per neighbor-list entry (i, j): the minimum-image separation r_ij = r_i − r_j, the unit
/// vector d from i to j, the surface gap h = |r_ij| − a_i − a_j (negative in contact).
#include "neighbors/NeighborList.hpp"

namespace shearjam {

struct PairGeometry {
  Vec3 rij;      ///< r_i − r_j (Lees–Edwards minimum image)
  Vec3 d;        ///< (r_j − r_i)/|r_ij|: unit vector from i to j
  double h = 0;  ///< surface gap
};

using PairGeometries = View1<PairGeometry>;

inline void computePairGeometry(const Box& box, const Positions& x, const View1<double>& radius,
                                const NeighborList& list, PairGeometries& geom) {
  const int N = static_cast<int>(x.extent(0));
  if (static_cast<int>(geom.extent(0)) < list.pairs)
    geom = PairGeometries("PairGeometry::entries", list.pairs);
  auto offsets = list.offsets;
  auto nbr = list.neighbors;
  auto g = geom;
  Kokkos::parallel_for(
      "PairGeometry::compute", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
        const Vec3 ri{x(i, 0), x(i, 1), x(i, 2)};
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const int j = nbr(k);
          PairGeometry p;
          p.rij = box.separation(ri, Vec3{x(j, 0), x(j, 1), x(j, 2)});
          const double dist = norm(p.rij);
          p.d = p.rij * (-1 / dist);
          p.h = dist - radius(i) - radius(j);
          g(k) = p;
        }
      });
}

/// The deepest overlap −h over the first `pairs` geometries (−1e300 when none).
inline double largestOverlap(const PairGeometries& g, int pairs) {
  double worst = -1e300;
  Kokkos::parallel_reduce(
      "Simulation::maxOverlap", RangePolicy(0, pairs),
      KOKKOS_LAMBDA(const int k, double& w) { w = math::max(w, -g(k).h); },
      Kokkos::Max<double>(worst));
  return worst;
}

}  // namespace shearjam
