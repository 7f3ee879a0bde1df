// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file PairForces.hpp
/// Rate-independent pair forces on each particle: the screened repulsion (Repulsion.hpp) and the
/// frictional contact (Contacts.hpp), each a pair term of the generic driver (PairSum.hpp),
/// which gives its virial in the same pass. A new pair force is a term struct, a line here, and
/// its name in kStressPartNames (observables/Stress.hpp): every output then carries its stress.
#include "physics/Contacts.hpp"
#include "physics/PairSum.hpp"
#include "physics/Repulsion.hpp"

namespace shearjam {

struct PairForceModel {
  Repulsion repulsion;  ///< screened repulsion
  ContactLaw contact;   ///< springs and friction
};

/// The terms, in the order of their virials.
enum PairTerm { kRepulsionTerm = 0, kContactTerm = 1, kPairTerms = 2 };

/// Σ_pairs −sym(r_ij ⊗ F_ij) of each term (not yet divided by the volume).
struct PairVirials {
  Sym3 term[kPairTerms];
};

/// Adds every term's forces and torques to column `col` of the right-hand side b (6 rows per
/// particle: force, torque), or, where `set`, writes their sum there; returns their virials.
inline PairVirials addPairForces(const PairForceModel& model, const View1<double>& radius,
                                 const NeighborList& list, const PairGeometries& geom,
                                 const ContactHistory& history, const View2<double>& b, int col,
                                 bool set) {
  PairVirials v;
  v.term[kRepulsionTerm] =
      addPairTerm("PairForces::repulsion", model.repulsion, radius, list, geom, b, col, set);
  v.term[kContactTerm] = addPairTerm("PairForces::contact", ContactTerm{model.contact, history},
                                     radius, list, geom, b, col, false);
  return v;
}

}  // namespace shearjam
