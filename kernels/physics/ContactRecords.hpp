// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ContactRecords.hpp
/// The force network at the current positions, one record per touching pair (i < j, h < 0):
/// the pair, its branch vector, normal force, tangential force and rolling torque on i, and its
/// state flags. The springs are constrained on a copy (the forces the next solve will apply here),
/// so writing a network never changes the trajectory. Compacted by a scan over the rows.
#include "physics/Contacts.hpp"

namespace shearjam {

struct ContactRecords {
  int count = 0;
  View2<int> pair;                ///< count × 2: i < j
  View2<double> branch;           ///< count × 3: from i to the nearest image of j [a]
  View1<double> normalForce;      ///< k_n δ, compressive > 0
  View2<double> tangentialForce;  ///< count × 3: on i, k_t ξ
  View2<double> rollingTorque;  ///< count × 3: on i, lever n × (−k_r ψ) (ContactLaw::rollingLever)
  View1<int> flags;             ///< ContactState flags
};

namespace detail {
KOKKOS_INLINE_FUNCTION void storeRow(const View2<double>& v, int row, const Vec3& a) {
  v(row, 0) = a.x, v(row, 1) = a.y, v(row, 2) = a.z;
}
}  // namespace detail

inline ContactRecords contactRecords(const ContactLaw& law, const NeighborList& list,
                                     const PairGeometries& geom, const View1<double>& radius,
                                     const ContactStates& state) {
  const int N = static_cast<int>(radius.extent(0));
  auto offsets = list.offsets;
  auto nbr = list.neighbors;
  View1<int> start("ContactRecords::start", N + 1);
  Kokkos::parallel_scan(
      "ContactRecords::count", RangePolicy(0, N),
      KOKKOS_LAMBDA(const int i, int& sum, const bool final) {
        if (final) start(i) = sum;
        for (int k = offsets(i); k < offsets(i + 1); ++k)
          if (nbr(k) > i && geom(k).h < 0) ++sum;
        if (final && i == N - 1) start(N) = sum;
      });
  ContactRecords r;
  auto last = Kokkos::subview(start, N);
  auto lastHost = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), last);
  r.count = N > 0 ? lastHost() : 0;
  r.pair = View2<int>("ContactRecords::pair", r.count, 2);
  r.branch = View2<double>("ContactRecords::branch", r.count, 3);
  r.normalForce = View1<double>("ContactRecords::normalForce", r.count);
  r.tangentialForce = View2<double>("ContactRecords::tangentialForce", r.count, 3);
  r.rollingTorque = View2<double>("ContactRecords::rollingTorque", r.count, 3);
  r.flags = View1<int>("ContactRecords::flags", r.count);
  const ContactRecords out = r;
  Kokkos::parallel_for(
      "ContactRecords::fill", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
        int c = start(i);
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const int j = nbr(k);
          const PairGeometry& g = geom(k);
          if (j < i || g.h >= 0) continue;
          ContactState s = state(k);
          if (!(s.flags & ContactState::kActive)) s = ContactState{};  // touching since the solve
          const double ai = radius(i), aj = radius(j), scale = law.springScale(ai, aj);
          law.constrain(g, ai, aj, s);
          const Vec3 ft = (law.kt * scale) * s.xi;
          const Vec3 tr = law.rollingLever(ai, aj) * cross(g.d, (-law.kr * scale) * s.psi);  // on i
          const Vec3 b = -g.rij;
          out.pair(c, 0) = i, out.pair(c, 1) = j;
          out.normalForce(c) = law.normalForce(g, ai, aj);
          detail::storeRow(out.branch, c, b);
          detail::storeRow(out.tangentialForce, c, ft);
          detail::storeRow(out.rollingTorque, c, tr);
          out.flags(c) = s.flags;
          ++c;
        }
      });
  return r;
}

}  // namespace shearjam
