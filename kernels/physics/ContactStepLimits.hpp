// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ContactStepLimits.hpp
/// What the contacts tell the time step (docs/model.md §Time integration): the largest slips
/// (the displacement rule, and the springs' terms of the error estimate), the slip of springs
/// about to load for the first time, the predicted releases of loaded springs, whose force
/// vanishes at once there, and the predicted touches of approaching pairs, whose springs start
/// to load there.
#include "physics/Contacts.hpp"

namespace shearjam {

/// The largest (Largest) or smallest value of f(i, j, k) over the list's pairs, each once
/// (i < j, entry k of row i): the loop the step limits below share. Where a pair does not
/// count, f returns notCounted<Largest>(), the reduction's identity, which is also the result
/// when no pair counts.
template <bool Largest>
KOKKOS_INLINE_FUNCTION double notCounted() {
  return Largest ? Kokkos::reduction_identity<double>::max()
                 : Kokkos::reduction_identity<double>::min();
}

template <bool Largest, class F>
double extremeOverPairs(const char* label, const NeighborList& list, const F& f) {
  const int N = static_cast<int>(list.offsets.extent(0)) - 1;
  auto offsets = list.offsets;
  auto nbr = list.neighbors;
  double result = 0;
  auto row = KOKKOS_LAMBDA(const int i, double& m) {
    for (int k = offsets(i); k < offsets(i + 1); ++k) {
      const int j = nbr(k);
      if (j < i) continue;
      const double v = f(i, j, k);
      m = Largest ? math::max(m, v) : math::min(m, v);
    }
  };
  if (Largest)
    Kokkos::parallel_reduce(label, RangePolicy(0, N), row, Kokkos::Max<double>(result));
  else
    Kokkos::parallel_reduce(label, RangePolicy(0, N), row, Kokkos::Min<double>(result));
  return result;
}

/// Largest sliding (if `sliding`) or rolling (if `rolling`) velocity over the active contacts
/// (bounds the step, docs/model.md). Linear in (W, rate): of a velocity difference, the difference.
/// Times dt, it is the largest change of a stretch; with `cones`, each change is taken at most
/// as its cone's diameter 2μ(F_n − F_CL)/k: a spring held on its cone cannot be off by more.
inline double largestContactSlip(const NeighborList& list, const PairGeometries& geom,
                                 const View1<double>& radius, const View2<double>& W, double rate,
                                 const ContactStates& state, bool sliding = true,
                                 bool rolling = true, double dt = 1.0,
                                 const ContactLaw* cones = nullptr) {
  const bool bounded = cones != nullptr;
  const ContactLaw law = bounded ? *cones : ContactLaw{};
  return extremeOverPairs<true>(
      "Contacts::largestSlip", list, KOKKOS_LAMBDA(const int i, const int j, const int k) {
        if (!(state(k).flags & ContactState::kActive)) return notCounted<true>();
        Vec3 ut, ur;
        contactVelocities(geom(k), radius(i), radius(j), load3(W, 6 * i, 0), load3(W, 6 * j, 0),
                          load3(W, 6 * i + 3, 0), load3(W, 6 * j + 3, 0), rate, ut, ur);
        double s = sliding ? dt * norm(ut) : 0.0, r = rolling ? dt * norm(ur) : 0.0;
        if (bounded) {
          double sCone, rCone;
          law.coneRadii(geom(k), radius(i), radius(j), sCone, rCone);
          s = math::min(s, 2 * sCone), r = math::min(r, 2 * rCone);
        }
        return math::max(s, r);
      });
}

/// Largest slip speed, sliding |U_t| or rolling |U_r|, of the springs about to load for the
/// first time: active, both stretches still zero (a contact's springs start at zero,
/// constrainContacts), with a positive cone (finite or not: below F_CL no friction acts). Such a
/// spring's loading halts its slip within a step the error controller, which knows only past
/// steps, cannot foresee (issue 34).
inline double largestOnsetSlip(const NeighborList& list, const PairGeometries& geom,
                               const View1<double>& radius, const View2<double>& W, double rate,
                               const ContactStates& state, const ContactLaw& law) {
  const double slip = extremeOverPairs<true>(
      "Contacts::largestOnsetSlip", list, KOKKOS_LAMBDA(const int i, const int j, const int k) {
        const ContactState& s = state(k);
        if (!(s.flags & ContactState::kFrictionActive)) return notCounted<true>();
        if (norm(s.xi) > 0 || norm(s.psi) > 0) return notCounted<true>();
        double sCone, rCone;
        law.coneRadii(geom(k), radius(i), radius(j), sCone, rCone);
        const bool sliding = sCone > 0, rolling = rCone > 0;
        if (!sliding && !rolling) return notCounted<true>();
        Vec3 ut, ur;
        contactVelocities(geom(k), radius(i), radius(j), load3(W, 6 * i, 0), load3(W, 6 * j, 0),
                          load3(W, 6 * i + 3, 0), load3(W, 6 * j + 3, 0), rate, ut, ur);
        return math::max(sliding ? norm(ut) : 0.0, rolling ? norm(ur) : 0.0);
      });
  return math::max(slip, 0.0);  // none: the reduction's identity is the lowest double
}

/// The longest step that runs at most `allowance`/J past the predicted release of any loaded
/// spring: the instant t* = −h/ḣ at which a touching pair (h < 0) that parts (ḣ > 0 at the
/// step's start) reaches h = 0. There the contact ends and its spring forces, k_t|ξ| and
/// k_r|ψ| (with the pair's spring scale), drop to zero at once: unlike the normal force, which
/// goes to zero with the overlap, and unlike a spring on a Coulomb cone, which shrinks with it.
/// So the velocities jump there, by J ≈ (1/a_i + 1/a_j)(k_t|ξ| + k_r|ψ|) across the pair (the
/// spheres' Stokes mobility, translation only: a scale, the controller's factor holds the rest),
/// and the part of the step after the jump costs about (dt − t*)·J of local error, which no
/// controller that extrapolates from past steps foresees. The largest double where no loaded
/// pair parts.
inline double longestStepPastReleases(const NeighborList& list, const PairGeometries& geom,
                                      const View1<double>& radius, const View2<double>& W,
                                      double rate, const ContactStates& state,
                                      const ContactLaw& law, double allowance) {
  return extremeOverPairs<false>(
      "Contacts::longestStepPastReleases", list,
      KOKKOS_LAMBDA(const int i, const int j, const int k) {
        const ContactState& s = state(k);
        if (!(s.flags & ContactState::kActive)) return notCounted<false>();
        const PairGeometry& g = geom(k);
        const double hdot =
            dot(relativeVelocity(g, load3(W, 6 * i, 0), load3(W, 6 * j, 0), rate), g.d);
        if (!(hdot > 0) || !(g.h < 0)) return notCounted<false>();
        const double mobility = 1 / radius(i) + 1 / radius(j);
        const double jump = mobility * law.springScale(radius(i), radius(j)) *
                            (law.kt * norm(s.xi) + law.kr * norm(s.psi));
        if (!(jump > 0)) return notCounted<false>();
        return -g.h / hdot + allowance / jump;
      });  // none: the reduction's identity, the largest double
}

/// The longest step that runs at most `allowance`/slip past the predicted first touch of any
/// approaching pair: t* = h/(−ḣ) for a pair apart (h > 0) that closes (ḣ < 0 at the step's
/// start), slip its sliding or rolling slip speed there. Once it touches, friction acts (law
/// without a critical load) and its springs load from zero, halting the slip inside the step:
/// the error after t* is about (dt − t*)·slip, as for a spring that starts to load at the step's
/// start (largestOnsetSlip). Lubrication slows the approach, so t* comes early: the bound errs
/// short. The largest double where no pair closes.
inline double longestStepPastTouches(const NeighborList& list, const PairGeometries& geom,
                                     const View1<double>& radius, const View2<double>& W,
                                     double rate, const ContactStates& state, const ContactLaw& law,
                                     double allowance) {
  const bool sliding = law.muS > 0, rolling = law.muR > 0;
  return extremeOverPairs<false>(
      "Contacts::longestStepPastTouches", list,
      KOKKOS_LAMBDA(const int i, const int j, const int k) {
        const PairGeometry& g = geom(k);
        if ((state(k).flags & ContactState::kActive) || !(g.h > 0)) return notCounted<false>();
        const Vec3 wi = load3(W, 6 * i, 0), wj = load3(W, 6 * j, 0);
        const double hdot = dot(relativeVelocity(g, wi, wj, rate), g.d);
        if (!(hdot < 0)) return notCounted<false>();
        Vec3 ut, ur;
        contactVelocities(g, radius(i), radius(j), wi, wj, load3(W, 6 * i + 3, 0),
                          load3(W, 6 * j + 3, 0), rate, ut, ur);
        const double slip = math::max(sliding ? norm(ut) : 0.0, rolling ? norm(ur) : 0.0);
        if (!(slip > 0)) return notCounted<false>();
        return g.h / -hdot + allowance / slip;
      });  // none: the reduction's identity, the largest double
}

}  // namespace shearjam
