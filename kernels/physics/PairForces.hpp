// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file PairForces.hpp
/// Rate-independent pair forces on each particle: the screened repulsion (Repulsion.hpp) and the
/// frictional contact (Contacts.hpp), each a pair term summed by the generic driver (PairSum.hpp).
#include "physics/Contacts.hpp"
#include "physics/PairSum.hpp"
#include "physics/Repulsion.hpp"

namespace shearjam {

struct PairForceModel {
  Repulsion repulsion;  ///< screened repulsion
  ContactLaw contact;   ///< springs and friction
};

/// Per particle: repulsion force (columns 0..2), contact force (3..5), contact torque (6..8).
using PartForces = Kokkos::View<double* [9], MemSpace>;

inline void computePairForces(const PairForceModel& model, const View1<double>& radius,
                              const NeighborList& list, const PairGeometries& geom,
                              const ContactHistory& history, const PartForces& forces) {
  sumOverPairs("PairForces::repulsion", model.repulsion, radius, list, geom, forces, 0);
  sumOverPairs("PairForces::contact", ContactTerm{model.contact, history}, radius, list, geom,
               forces, 3, 6);
}

/// b(:,col) = (F_R + F_C, T_C), plus b(:,col) itself if `add`.
inline void setPairForces(const PartForces& f, const View2<double>& b, int col, bool add) {
  Kokkos::parallel_for(
      "Simulation::pairForcesRhs", RangePolicy(0, static_cast<int>(f.extent(0))),
      KOKKOS_LAMBDA(const int i) {
        for (int q = 0; q < 3; ++q) {
          b(6 * i + q, col) = (add ? b(6 * i + q, col) : 0.0) + f(i, q) + f(i, 3 + q);
          b(6 * i + 3 + q, col) = (add ? b(6 * i + 3 + q, col) : 0.0) + f(i, 6 + q);
        }
      });
}

}  // namespace shearjam
