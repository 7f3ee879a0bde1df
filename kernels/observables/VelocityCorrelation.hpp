// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file VelocityCorrelation.hpp
/// The pair sums of the velocity correlation (paper eq. for c(r)): for every pair i < j with
/// Lees–Edwards minimum-image distance r < bins·width, bin ⌊r/width⌋ gains v_i·v_j and one count.
/// c(r) = sum/count per bin. All pairs, O(N²): a few ms at N = 2000 per sample.
#include "core/Box.hpp"
#include "neighbors/NeighborList.hpp"

namespace shearjam {

/// Adds the pair sums of velocities v (N × 3) at positions x into sums and counts (per bin).
inline void addVelocityCorrelation(const Box& box, const Positions& x, const View2<double>& v,
                                   double width, View1<double> sums, View1<double> counts) {
  const int N = static_cast<int>(x.extent(0));
  const int bins = static_cast<int>(sums.extent(0));
  ScatterAdd<View1<double>> s(sums), c(counts);
  Kokkos::parallel_for(
      "VelocityCorrelation::pairs", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
        auto sa = s.access();
        auto ca = c.access();
        const Vec3 ri{x(i, 0), x(i, 1), x(i, 2)};
        for (int j = i + 1; j < N; ++j) {
          const double r = norm(box.separation(ri, Vec3{x(j, 0), x(j, 1), x(j, 2)}));
          const int b = static_cast<int>(r / width);
          if (b >= bins) continue;
          sa(b) += v(i, 0) * v(j, 0) + v(i, 1) * v(j, 1) + v(i, 2) * v(j, 2);
          ca(b) += 1.0;
        }
      });
  Kokkos::Experimental::contribute(sums, s);
  Kokkos::Experimental::contribute(counts, c);
}

}  // namespace shearjam
