// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ColumnSums.hpp
/// A parallel_reduce over rows into `count` sums at once (the per-column dot products that PCG
/// fuses into its kernels), written once for every backend: row(i, sums) adds its terms.
#include "core/Spaces.hpp"

namespace shearjam {

/// The most right-hand sides one PCG solve takes (stress control uses two).
constexpr int kMaxColumns = 4;

/// Calls row.row<NC>(args...) with NC = ncol as a compile-time constant (kMaxColumns above 3):
/// the kernels' per-column accumulators then stay in registers.
template <class Row, class... Args>
KOKKOS_INLINE_FUNCTION void withColumnCount(const Row& row, int ncol, Args... args) {
  switch (ncol) {
    case 1:
      return row.template row<1>(args...);
    case 2:
      return row.template row<2>(args...);
    case 3:
      return row.template row<3>(args...);
    default:
      return row.template row<kMaxColumns>(args...);
  }
}

/// Per-column scalars (α, β) passed by value into kernels: no host-to-device copy.
struct ColumnScalars {
  double v[kMaxColumns] = {};

  /// Column c's value as the first of a one-column set (a solve of that column alone).
  KOKKOS_INLINE_FUNCTION ColumnScalars of(int c) const {
    ColumnScalars one;
    one.v[0] = v[c];
    return one;
  }
};

using HostSums = Kokkos::View<double*, HostSpace>;

template <class Row>
struct ColumnSumsFunctor {
  using value_type = double[];
  Row row;
  int value_count;

  KOKKOS_INLINE_FUNCTION void operator()(const int i, value_type sums) const { row(i, sums); }
  KOKKOS_INLINE_FUNCTION void init(value_type sums) const {
    for (int k = 0; k < value_count; ++k) sums[k] = 0;
  }
  KOKKOS_INLINE_FUNCTION void join(value_type dst, const value_type src) const {
    for (int k = 0; k < value_count; ++k) dst[k] += src[k];
  }
  KOKKOS_INLINE_FUNCTION void join(volatile value_type dst, const volatile value_type src) const {
    for (int k = 0; k < value_count; ++k) dst[k] += src[k];  // Kokkos 3.x joins volatile
  }
};

/// sums(k) = Σ_{i < n} the k-th term of row(i, ·), k < sums.extent(0). Blocks until done.
template <class Row>
void reduceColumns(const char* label, int n, const Row& row, const HostSums& sums) {
  const ColumnSumsFunctor<Row> f{row, static_cast<int>(sums.extent(0))};
  Kokkos::parallel_reduce(label, RangePolicy(0, n), f, sums);
}

/// row(k, sums): adds v(k, c)² to sums[c] for every column c < ncol.
struct SquaredNorms {
  View2<double> v;
  int ncol;

  KOKKOS_INLINE_FUNCTION void operator()(const int k, double* sums) const {
    for (int c = 0; c < ncol; ++c) sums[c] += v(k, c) * v(k, c);
  }
};

/// sums(c) = |v(:, c)|² for every column c < sums.extent(0).
inline void squaredNorms(const char* label, const View2<double>& v, const HostSums& sums) {
  reduceColumns(label, static_cast<int>(v.extent(0)),
                SquaredNorms{v, static_cast<int>(sums.extent(0))}, sums);
}

}  // namespace shearjam
