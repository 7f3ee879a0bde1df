// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Rattlers.hpp
/// Contact number of the non-rattler network: repeatedly drop particles with fewer than
/// `threshold` contacts among the remaining ones, until none changes (docs/model.md §Observables).
#include "neighbors/PairGeometry.hpp"

namespace shearjam {

struct ContactNetwork {
  double Z = 0;         ///< mean contacts per non-rattler
  int nonRattlers = 0;  ///< particles left in the network
  int contacts = 0;     ///< contacts (pairs) among all particles
};

/// A pair is in contact when its gap h < 0.
inline ContactNetwork contactNetwork(const NeighborList& list, const PairGeometries& geom, int N,
                                     int threshold) {
  View1<int> active("Rattlers::active", N), count("Rattlers::count", N);
  Kokkos::deep_copy(active, 1);
  auto offsets = list.offsets;
  auto nbr = list.neighbors;
  ContactNetwork net;
  int entries = 0;
  Kokkos::parallel_reduce(
      "Rattlers::contacts", RangePolicy(0, list.pairs),
      KOKKOS_LAMBDA(const int k, int& n) { n += geom(k).h < 0 ? 1 : 0; }, entries);
  net.contacts = entries / 2;
  for (int changed = 1; changed > 0;) {
    Kokkos::parallel_for(
        "Rattlers::count", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
          int c = 0;
          for (int k = offsets(i); k < offsets(i + 1); ++k)
            c += (geom(k).h < 0 && active(nbr(k))) ? 1 : 0;
          count(i) = c;
        });
    changed = 0;
    Kokkos::parallel_reduce(
        "Rattlers::prune", RangePolicy(0, N),
        KOKKOS_LAMBDA(const int i, int& n) {
          if (active(i) && count(i) < threshold) {
            active(i) = 0;
            ++n;
          }
        },
        changed);
  }
  int bonds = 0, alive = 0;
  Kokkos::parallel_reduce(
      "Rattlers::bonds", RangePolicy(0, N),
      KOKKOS_LAMBDA(const int i, int& b) { b += active(i) ? count(i) : 0; }, bonds);
  Kokkos::parallel_reduce(
      "Rattlers::alive", RangePolicy(0, N), KOKKOS_LAMBDA(const int i, int& a) { a += active(i); },
      alive);
  net.nonRattlers = alive;
  net.Z = alive > 0 ? static_cast<double>(bonds) / alive : 0;
  return net;
}

}  // namespace shearjam
