// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file PairForces.hpp
/// Rate-independent pair forces on each particle: the screened repulsion (Repulsion.hpp) and the
/// frictional contact (Contacts.hpp), each a pair term of the generic driver (PairSum.hpp),
/// which gives its virial in the same pass. The terms are one list (pairTerms): a new pair
/// force is its struct, its parameters in PairForceModel and one entry there; its stress part,
/// named by its kName, then comes in every output (observables/Stress.hpp).
#include <array>
#include <tuple>
#include <type_traits>
#include <utility>

#include "physics/Contacts.hpp"
#include "physics/PairSum.hpp"
#include "physics/Repulsion.hpp"

namespace shearjam {

struct PairForceModel {
  Repulsion repulsion;  ///< screened repulsion
  ContactLaw contact;   ///< springs and friction
};

/// The pair terms of an evaluation, made from the model and the springs' history, in the order
/// of their virials and stress parts. Each is a plain struct with kName (its stress part's name in
/// every output), kTorque and onFirst (PairSum.hpp).
inline auto pairTerms(const PairForceModel& model, const ContactHistory& history) {
  return std::make_tuple(model.repulsion, ContactTerm{model.contact, history});
}

using PairTerms = decltype(pairTerms(std::declval<const PairForceModel&>(),
                                     std::declval<const ContactHistory&>()));
inline constexpr int kPairTerms = static_cast<int>(std::tuple_size_v<PairTerms>);

namespace detail {
// Over the tuple's types directly: nvcc 11.8 cannot expand a pack of tuple_element_t.
template <class... T>
constexpr std::array<const char*, sizeof...(T)> pairTermNames(const std::tuple<T...>*) {
  return {T::kName...};
}
template <class Term, class... T>
constexpr int pairTermIndex(const std::tuple<T...>*) {
  constexpr bool same[] = {std::is_same_v<Term, T>...};
  for (std::size_t i = 0; i < sizeof...(T); ++i)
    if (same[i]) return static_cast<int>(i);
  return -1;
}
}  // namespace detail

/// The terms' names, in their order.
inline constexpr std::array<const char*, kPairTerms> kPairTermNames =
    detail::pairTermNames(static_cast<const PairTerms*>(nullptr));
/// The place of a term in the list (for the outputs that single one out, e.g. the contact stress).
template <class Term>
inline constexpr int kPairTermIndex =
    detail::pairTermIndex<Term>(static_cast<const PairTerms*>(nullptr));
inline constexpr int kRepulsionTerm = kPairTermIndex<Repulsion>;
inline constexpr int kContactTerm = kPairTermIndex<ContactTerm>;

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
  const PairTerms terms = pairTerms(model, history);
  // The first term sets the rows, the rest add; each kernel is labelled by its term's name.
  auto add = [&](int index, const auto& term) {
    v.term[index] = addPairTerm(std::decay_t<decltype(term)>::kName, term, radius, list, geom, b,
                                col, set && index == 0);
  };
  std::apply(
      [&](const auto&... term) {
        int index = 0;
        (add(index++, term), ...);
      },
      terms);
  return v;
}

}  // namespace shearjam
