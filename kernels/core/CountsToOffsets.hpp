// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file CountsToOffsets.hpp
/// The scan step of the count → scan → fill pattern (CSR rows built in parallel).
#include "core/Spaces.hpp"

namespace shearjam {

/// offsets(1..n) hold the rows' counts and offsets(0) = 0; makes them running sums in place,
/// so that row k is [offsets(k), offsets(k + 1)). Returns the total, offsets(n).
inline int countsToOffsets(const View1<int>& offsets, int n) {
  Kokkos::parallel_scan(
      "countsToOffsets", RangePolicy(1, n + 1),
      KOKKOS_LAMBDA(const int k, int& sum, const bool final) {
        sum += offsets(k);
        if (final) offsets(k) = sum;
      });
  int total = 0;
  Kokkos::deep_copy(total, Kokkos::subview(offsets, n));
  return total;
}

}  // namespace shearjam
