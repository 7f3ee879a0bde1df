// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Contacts.hpp
/// Frictional contacts (docs/model.md §Contacts; the paper's SM after Luding 2008), with n = d the
/// unit vector from i to j and δ = −h > 0 the overlap:
///   normal   F_n,i = −k_n δ n
///   sliding  F_s,i = +k_t ξ,  |F_s| ≤ μ_s F_n;  dξ/dt = U_t = P_n[(U_j − U_i) − (a_iΩ_i + a_jΩ_j)
///   × n] rolling  F_r = −k_r ψ,    |F_r| ≤ μ_r F_n;  dψ/dt = U_r = a_ij (Ω_i − Ω_j) × n,
///            a_ij = 2a_ia_j/(a_i + a_j), torque only: T_r,i = a_ij n × F_r, T_r,j = −T_r,i
///   torques  T_i = a_i n × F_s,i + T_r,i;  on j: force −F_i, torque a_j n × F_s,i − T_r,i.
/// LF_DEM's conventions (docs/conventions.md): springs k_n, k_t, k_r × (a_i + a_j)/2
/// (`meanRadiusSprings`), and the rolling couple over the radii, T_r,i = a_i n × F_r,
/// T_r,j = −a_j n × F_r (`rollingOverRadii`; then the pair's torques do not cancel), and the
/// sliding stretch projected onto the turning tangent plane, shortening, the rolling one left as
/// it is (`projectSprings`), where ours turns both keeping their length.
/// U_t is the slip of j's surface relative to i's, so +k_t ξ on i is restoring; seen from j
/// (n → −n) U_t changes sign and U_r does not: ξ_ji = −ξ_ij, ψ_ji = ψ_ij.
/// A pair's stretches are stored once, on the list entry of the smaller index (i < j).
#include "core/GeneralizedVector.hpp"
#include "neighbors/PairGeometry.hpp"

namespace shearjam {

/// One pair's spring history. Zero (and inactive) unless the pair overlaps.
struct ContactState {
  Vec3 xi;   ///< sliding stretch, from the smaller index's side
  Vec3 psi;  ///< rolling stretch
  int flags = 0;

  static constexpr int kActive = 1;          ///< in contact (stretches are kept)
  static constexpr int kSliding = 2;         ///< on the sliding cone (or no sliding friction)
  static constexpr int kRollingCapped = 4;   ///< on the rolling cone
  static constexpr int kFrictionActive = 8;  ///< friction acts (μ_s > 0 and F_n above F_CL)
};

using ContactStates = View1<ContactState>;

/// The contact law: stiffnesses, Coulomb coefficients (may be inf), activation.
struct ContactLaw {
  double kn = 0, kt = 0, kr = 0;
  double muS = 0, muR = 0;
  double criticalLoad = 0;  ///< F_CL: friction only beyond it, caps μ(F_n − F_CL); 0 = always on
  bool meanRadiusSprings = false;  ///< k × (a_i + a_j)/2 per pair (LF_DEM), radii in units of a
  bool rollingOverRadii = false;   ///< rolling couple lever a_i on i, a_j on j (LF_DEM), not a_ij
  /// the sliding stretch projected onto the tangent plane (shortening) and the rolling one left
  /// as it is (LF_DEM), instead of both turned keeping their length
  bool projectSprings = false;

  KOKKOS_INLINE_FUNCTION bool frictional() const { return muS > 0 || muR > 0; }

  /// The pair's factor on k_n, k_t, k_r.
  KOKKOS_INLINE_FUNCTION double springScale(double ai, double aj) const {
    return meanRadiusSprings ? 0.5 * (ai + aj) : 1.0;
  }

  /// Normal force magnitude k_n δ (> 0 in contact).
  KOKKOS_INLINE_FUNCTION double normalForce(const PairGeometry& g, double ai, double aj) const {
    return -kn * springScale(ai, aj) * g.h;
  }

  /// The rolling couple's lever on i.
  KOKKOS_INLINE_FUNCTION double rollingLever(double ai, double aj) const {
    return rollingOverRadii ? ai : 2 * ai * aj / (ai + aj);
  }

  /// Force and torque on i for entry (i, j); `side` = +1 if s is stored from i's side, −1 if j's.
  KOKKOS_INLINE_FUNCTION void onFirst(const PairGeometry& g, double ai, double aj,
                                      const ContactState& s, double side, Vec3& force,
                                      Vec3& torque) const {
    force = Vec3{}, torque = Vec3{};
    if (g.h >= 0) return;
    const Vec3& n = g.d;
    const double k = springScale(ai, aj);
    const Vec3 fs = (side * kt * k) * s.xi;    // F_s,i = k_t ξ_ij
    const Vec3 fr = (-kr * k) * s.psi;         // F_r = −k_r ψ (same from both sides)
    force = -normalForce(g, ai, aj) * n + fs;  // −k_n δ n + F_s
    // a_i n × F_s + a_ij n × F_r (seen from j, n → −n: the couple changes sign)
    torque = ai * cross(n, fs) + rollingLever(ai, aj) * cross(n, fr);
  }

  /// The stretches at which the sliding and rolling springs reach their Coulomb cones,
  /// μ (F_n − F_CL) / k (0 where friction does not act, inf for μ = inf).
  KOKKOS_INLINE_FUNCTION void coneRadii(const PairGeometry& g, double ai, double aj,
                                        double& sliding, double& rolling) const {
    const double fn = normalForce(g, ai, aj);
    const double load = criticalLoad > 0 ? fn - criticalLoad : fn;
    const double k = springScale(ai, aj);
    sliding = load > 0 && muS > 0 ? muS * load / (kt * k) : 0.0;
    rolling = load > 0 && muR > 0 ? muR * load / (kr * k) : 0.0;
  }

  /// Keeps the stretches of a contact on the current tangent plane and inside the Coulomb cones.
  KOKKOS_INLINE_FUNCTION void constrain(const PairGeometry& g, double ai, double aj,
                                        ContactState& s) const {
    if (projectSprings) {
      s.xi = tangential(s.xi, g.d);
    } else {
      s.xi = rotateIntoPlane(s.xi, g.d);
      s.psi = rotateIntoPlane(s.psi, g.d);
    }
    const double k = springScale(ai, aj);
    const double fn = normalForce(g, ai, aj);
    const double load = criticalLoad > 0 ? fn - criticalLoad : fn;  // F_n − F_CL
    s.flags = ContactState::kActive;
    if (load > 0 && frictional()) s.flags |= ContactState::kFrictionActive;
    if (load <= 0 || muS == 0) {
      s.xi = Vec3{};
      s.flags |= ContactState::kSliding;
    } else if (cap(s.xi, kt * k, muS * load)) {
      s.flags |= ContactState::kSliding;
    }
    if (load <= 0 || muR == 0)
      s.psi = Vec3{};
    else if (cap(s.psi, kr * k, muR * load))
      s.flags |= ContactState::kRollingCapped;
  }

  /// Projects v onto the plane normal to n and restores its length (Luding 2008: the spring
  /// turns with the contact instead of shrinking).
  KOKKOS_INLINE_FUNCTION static Vec3 rotateIntoPlane(const Vec3& v, const Vec3& n) {
    const Vec3 p = tangential(v, n);
    const double lp = norm(p);
    return lp > 0 ? p * (norm(v) / lp) : Vec3{};
  }

  /// Coulomb: if k|s| > limit, rescale s onto the cone (|k s| = limit). True when capped.
  KOKKOS_INLINE_FUNCTION static bool cap(Vec3& s, double k, double limit) {
    const double f = k * norm(s);
    if (!(f > limit)) return false;  // limit = inf never caps
    s = s * (limit / f);
    return true;
  }
};

/// U_j − U_i of entry (i, j) from the non-affine W: W_j − W_i + γ̇ (y_j − y_i) e_x, with
/// y_j − y_i = −r_ij,y (minimum image; rij carries the Lees–Edwards jump).
KOKKOS_INLINE_FUNCTION Vec3 relativeVelocity(const PairGeometry& g, const Vec3& wi, const Vec3& wj,
                                             double rate) {
  return wj - wi + Vec3{-rate * g.rij.y, 0, 0};
}

/// Relative velocities of entry (i, j) from the velocities V = W + V∞ (docs/model.md §Contacts):
/// slip U_t of j's surface relative to i's, and rolling U_r. rij carries the Lees–Edwards jump.
KOKKOS_INLINE_FUNCTION void contactVelocities(const PairGeometry& g, double ai, double aj,
                                              const Vec3& wi, const Vec3& wj, const Vec3& oi,
                                              const Vec3& oj, double rate, Vec3& ut, Vec3& ur) {
  const Vec3 omegaInf{0, 0, -0.5 * rate};
  const Vec3 du = relativeVelocity(g, wi, wj, rate);
  const Vec3 spin = ai * (oi + omegaInf) + aj * (oj + omegaInf);
  ut = tangential(du - cross(spin, g.d), g.d);
  ur = (2 * ai * aj / (ai + aj)) * cross(oi - oj, g.d);
}

/// Spring history of every pair, indexed by neighbor entry (valid on entries with i < j).
struct ContactHistory {
  ContactStates state;  ///< current stretches
  View1<int> mirror;    ///< entry (j, i) of entry (i, j)

  /// State of entry k of row i, and the side it is stored from.
  KOKKOS_INLINE_FUNCTION const ContactState& of(int i, int j, int k, double& side) const {
    side = i < j ? 1.0 : -1.0;
    return state(i < j ? k : mirror(k));
  }
};

/// The contact as a pair term (physics/PairSum.hpp): the normal spring and the sliding and
/// rolling springs of the history, on touching pairs (h < 0).
struct ContactTerm {
  ContactLaw law;
  ContactHistory history;

  static constexpr const char* kName = "contact";
  static constexpr bool kTorque = true;
  KOKKOS_INLINE_FUNCTION bool onFirst(int i, int j, int k, const PairGeometry& g, double ai,
                                      double aj, Vec3& force, Vec3& torque) const {
    if (g.h >= 0) return false;
    double side;
    const ContactState& s = history.of(i, j, k, side);
    law.onFirst(g, ai, aj, s, side, force, torque);
    return true;
  }
};

namespace detail {
KOKKOS_INLINE_FUNCTION int findInRow(const View1<int>& offsets, const View1<int>& nbr, int row,
                                     int j) {
  for (int k = offsets(row); k < offsets(row + 1); ++k)
    if (nbr(k) == j) return k;
  return -1;
}
}  // namespace detail

/// After a neighbor-list rebuild: carries each pair's history from `oldList` (particles keep their
/// indices, so the pair (i, j) is the key) and finds every entry's mirror.
inline void carryContactHistory(const NeighborList& oldList, const ContactStates& oldState,
                                const NeighborList& list, ContactHistory& h) {
  const int N = static_cast<int>(list.offsets.extent(0)) - 1;
  ContactStates state("Contacts::state", list.pairs);
  View1<int> mirror("Contacts::mirror", list.pairs);
  auto offsets = list.offsets;
  auto nbr = list.neighbors;
  auto oldOffsets = oldList.offsets;
  auto oldNbr = oldList.neighbors;
  const bool hasOld = oldState.extent(0) > 0 && oldOffsets.extent(0) == offsets.extent(0);
  Kokkos::parallel_for(
      "Contacts::carryHistory", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const int j = nbr(k);
          mirror(k) = detail::findInRow(offsets, nbr, j, i);
          if (i < j && hasOld) {
            const int old = detail::findInRow(oldOffsets, oldNbr, i, j);
            if (old >= 0) state(k) = oldState(old);
          }
        }
      });
  h.state = state;
  h.mirror = mirror;
}

/// At the current geometry: clears separated pairs, starts new contacts with zero stretch,
/// turns stretches onto the tangent plane and applies the Coulomb caps.
inline void constrainContacts(const ContactLaw& law, const NeighborList& list,
                              const PairGeometries& geom, const View1<double>& radius,
                              const ContactHistory& h) {
  const int N = static_cast<int>(list.offsets.extent(0)) - 1;
  auto offsets = list.offsets;
  auto nbr = list.neighbors;
  auto state = h.state;
  Kokkos::parallel_for(
      "Contacts::constrain", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const int j = nbr(k);
          if (j < i) continue;
          ContactState s = state(k);
          if (geom(k).h >= 0)
            s = ContactState{};
          else
            law.constrain(geom(k), radius(i), radius(j), s);
          state(k) = s;
        }
      });
}

/// to = from + (U_t, U_r) dt on every active contact, velocities from the non-affine W (6N × 1).
inline void advanceContacts(const NeighborList& list, const PairGeometries& geom,
                            const View1<double>& radius, const View2<double>& W, double rate,
                            double dt, const ContactStates& from, const ContactStates& to) {
  const int N = static_cast<int>(radius.extent(0));
  auto offsets = list.offsets;
  auto nbr = list.neighbors;
  Kokkos::parallel_for(
      "Contacts::advance", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const int j = nbr(k);
          if (j < i) continue;
          ContactState s = from(k);
          if (s.flags & ContactState::kActive) {
            Vec3 ut, ur;
            contactVelocities(geom(k), radius(i), radius(j), load3(W, 6 * i, 0), load3(W, 6 * j, 0),
                              load3(W, 6 * i + 3, 0), load3(W, 6 * j + 3, 0), rate, ut, ur);
            s.xi += ut * dt;
            s.psi += ur * dt;
          }
          to(k) = s;
        }
      });
}

/// The contacts a step's final advance starts from, in place of `stage` (the last stage's
/// constrained states), beside the step's start `live`: a contact the stage found parted loses
/// its spring, and with `adoptNew` one it found new starts with zero stretch, active; the others
/// keep their springs of the start. (LF_DEM's corrector increments the contacts its predictor
/// left: Interaction::updateState.)
inline void contactsOfTheStage(const NeighborList& list, const ContactStates& live,
                               const ContactStates& stage, bool adoptNew) {
  const int N = static_cast<int>(list.offsets.extent(0)) - 1;
  auto offsets = list.offsets;
  auto nbr = list.neighbors;
  Kokkos::parallel_for(
      "Contacts::ofTheStage", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          if (nbr(k) < i) continue;
          const bool atStart = live(k).flags & ContactState::kActive;
          const bool atStage = stage(k).flags & ContactState::kActive;
          ContactState s = live(k);
          if (!atStage)
            s = ContactState{};
          else if (!atStart && adoptNew)
            s = ContactState{}, s.flags = stage(k).flags;
          stage(k) = s;
        }
      });
}

/// Counts of contact states (pairs, not entries).
struct ContactCensus {
  int contacts = 0;       ///< overlapping pairs
  int frictional = 0;     ///< contacts where friction acts
  int sticking = 0;       ///< frictional contacts inside the sliding cone
  int rollingCapped = 0;  ///< contacts on the rolling cone
  int interacting = 0;    ///< pairs within the lubrication range (2h/(a_i+a_j) < ξ_max)

  /// Frictional contacts per interacting pair (the stress-activated fraction of constraints).
  double frictionalFraction() const {
    return interacting > 0 ? static_cast<double>(frictional) / interacting : 0;
  }
  double share(int n) const { return contacts > 0 ? static_cast<double>(n) / contacts : 0; }
};

/// The census of the constrained states (call after constrainContacts at the same geometry).
struct CensusSum {
  using value_type = int[];
  int value_count = 5;  // contacts, frictional, sticking, rolling-capped, interacting
  NeighborList list;
  PairGeometries geom;
  View1<double> radius;
  ContactStates state;
  double xiMax = 0;

  KOKKOS_INLINE_FUNCTION void operator()(const int i, int* c) const {
    for (int k = list.offsets(i); k < list.offsets(i + 1); ++k) {
      const int j = list.neighbors(k);
      if (j < i) continue;
      const int f = state(k).flags;
      c[4] += 2 * geom(k).h / (radius(i) + radius(j)) < xiMax ? 1 : 0;
      if (!(f & ContactState::kActive)) continue;
      const bool friction = f & ContactState::kFrictionActive;
      c[0] += 1;
      c[1] += friction ? 1 : 0;
      c[2] += (friction && !(f & ContactState::kSliding)) ? 1 : 0;
      c[3] += (f & ContactState::kRollingCapped) ? 1 : 0;
    }
  }
  KOKKOS_INLINE_FUNCTION void init(int* c) const {
    for (int q = 0; q < 5; ++q) c[q] = 0;
  }
  KOKKOS_INLINE_FUNCTION void join(int* d, const int* s) const {
    for (int q = 0; q < 5; ++q) d[q] += s[q];
  }
  KOKKOS_INLINE_FUNCTION void join(volatile int* d, const volatile int* s) const {
    for (int q = 0; q < 5; ++q) d[q] += s[q];
  }
};

inline ContactCensus contactCensus(const NeighborList& list, const PairGeometries& geom,
                                   const View1<double>& radius, double xiMax,
                                   const ContactStates& state) {
  CensusSum f;
  f.list = list, f.geom = geom, f.radius = radius, f.state = state, f.xiMax = xiMax;
  int c[5] = {0, 0, 0, 0, 0};
  Kokkos::parallel_reduce("Contacts::census", RangePolicy(0, static_cast<int>(radius.extent(0))), f,
                          c);
  return {c[0], c[1], c[2], c[3], c[4]};
}

}  // namespace shearjam
