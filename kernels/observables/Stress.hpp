// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Stress.hpp
/// Particle stress by part, as sums over pairs (divide by the volume for σ):
///   hydrodynamic  Σ_pairs −sym(r_ij ⊗ F^lub_i) + Σ_i (20/3)πη a_i³ E∞ (the last: `oneBody`)
///   each pair term (repulsion, contact)  Σ_pairs −sym(r_ij ⊗ F_ij): its virial, which the
///   pair driver sums with its forces (PairSum.hpp, PairForces.hpp)
/// F^lub_i = −R_pair·(V − 0) uses absolute velocities V = W + V∞ (W: non-affine solution).
/// The lubrication stresslet as a force dipole is exact for the singular terms: it reproduces
/// Jeffrey's (1992) X^M, Y^M and Y^H sums (tests/LubricationTest.cpp), and, unlike a per-function
/// assembly, cannot mix up Y^H and Y^M.
/// Two routes (physics.stresslet, docs/validation/stresslet.md): "dipole" uses the lever
/// r_ij = a_i + a_j + h; "resistance" is Jeffrey's S = G̃·U + H̃·Ω + M:E∞ with their 1/ξ and
/// log(1/ξ) terms, whose pair sums are the dipole's with the lever a_i + a_j: the non-affine
/// part scales by (a_i + a_j)/|r_ij|, the strain part (its velocity is E∞·r_ij too) by its
/// square.
#include <array>

#include "physics/PairForces.hpp"
#include "physics/ResistanceOperator.hpp"

namespace shearjam {

/// The hydrodynamic part, then one per pair term in its order (PairForces.hpp's pairTerms).
enum StressPart {
  kHydro = 0,
  kRepulsion = 1 + kRepulsionTerm,
  kContact = 1 + kContactTerm,
  kStressParts = 1 + kPairTerms
};
namespace detail {
constexpr std::array<const char*, kStressParts> stressPartNames() {
  std::array<const char*, kStressParts> n{"hydro"};
  for (int t = 0; t < kPairTerms; ++t) n[1 + t] = kPairTermNames[t];
  return n;
}
}  // namespace detail
/// The parts' names as every output spells them (series columns, summary fields, datasets).
inline constexpr std::array<const char*, kStressParts> kStressPartNames = detail::stressPartNames();

enum class StressletRoute { Dipole, Resistance };

/// Row i of the hydrodynamic stress sum (Sym3's component order): its lubrication stresslets and
/// its one-body stresslet, for the velocities W(:, column) at the rate.
struct HydroStressSum {
  View1<double> radius;
  NeighborList list;
  PairGeometries geom;
  PairResistances lub;
  View2<double> W;  ///< non-affine velocities
  int column = 0;
  double rate = 0;  ///< γ̇ of the affine part of V
  double sixPiEta = 1;
  bool oneBody = true;  ///< the Einstein stresslet of each sphere (LF_DEM has none)
  /// Resistance route, LF_DEM's: a touching pair is a dashpot, its stresslet the force dipole
  /// over r_ij (LF_DEM's contact virial), as its E∞ forcing is (ResistanceOperator::contactLever).
  bool touchingAsDipoles = false;
  StressletRoute route = StressletRoute::Dipole;

  KOKKOS_INLINE_FUNCTION void operator()(const int i, double* s) const {
    const Vec3 wInf{0, 0, -0.5 * rate};  // Ω∞ = −(γ̇/2) e_z
    const Vec3 ui = load3(W, 6 * i, column), oi = load3(W, 6 * i + 3, column), wi = oi + wInf;
    const double ai = radius(i);
    // Einstein stresslet (20/3)πη a³ E∞, E∞_xy = γ̇/2.
    Sym3 einstein;
    einstein.xy = oneBody ? (20.0 / 3) / 6 * sixPiEta * ai * ai * ai * 0.5 * rate : 0.0;
    addTo(s, einstein);
    for (int k = list.offsets(i); k < list.offsets(i + 1); ++k) {
      const int j = list.neighbors(k);
      const PairGeometry& g = geom(k);
      // Each pair is visited from both ends: weight 1/2.
      const Vec3 dUaffine{rate * g.rij.y, 0, 0};
      const Vec3 oj = load3(W, 6 * j + 3, column), wj = oj + wInf;
      Vec3 f, t;
      if (route == StressletRoute::Dipole || (touchingAsDipoles && g.h <= 0)) {
        lub(k).apply(ui - load3(W, 6 * j, column) + dUaffine, wi, wj, f, t);
        addTo(s, symOuter(g.rij, f) * 0.5);  // −sym(r ⊗ F^lub), F^lub = −f
      } else {
        // S = G̃·(U − U∞) + H̃·(Ω − Ω∞) + M:E∞: the non-affine motion, and the strain E∞·r_ij
        // alone (the truncated Y^A, Y^B cancel the rigid rotation Ω∞ only at contact).
        const double lever = (ai + radius(j)) / norm(g.rij);
        lub(k).apply(ui - load3(W, 6 * j, column), oi, oj, f, t);
        Vec3 fE;
        lub(k).apply(Vec3{0.5 * rate * g.rij.y, 0.5 * rate * g.rij.x, 0}, Vec3{}, Vec3{}, fE, t);
        addTo(s, symOuter(g.rij, f * lever + fE * (lever * lever)) * 0.5);
      }
    }
  }
};

/// Sums of the parts (not yet divided by the volume).
struct StressParts {
  Sym3 part[kStressParts];
};

/// The hydrodynamic part from its sum, and the pair terms' virials where given (they depend on
/// the configuration alone: addPairForces gave them with the forces of the same evaluation).
inline StressParts computeStress(const HydroStressSum& hydro, const PairVirials* pairs = nullptr) {
  double s[6] = {};
  reduceColumns("Stress::hydro", static_cast<int>(hydro.radius.extent(0)), hydro, HostSums(s, 6));
  StressParts out;
  out.part[kHydro] = Sym3{s[0], s[1], s[2], s[3], s[4], s[5]};
  if (pairs)
    for (int t = 0; t < kPairTerms; ++t) out.part[1 + t] = pairs->term[t];
  return out;
}

}  // namespace shearjam
