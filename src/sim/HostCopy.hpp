// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file HostCopy.hpp
/// Host copies of device Views as plain vectors (for files and checkpoints).
#include <vector>

#include "core/Spaces.hpp"

namespace shearjam {

/// The elements of a 1D View (or any contiguous View) in memory order.
template <class V>
std::vector<typename V::non_const_value_type> toHostVector(const V& v) {
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), v);
  return std::vector<typename V::non_const_value_type>(h.data(), h.data() + h.size());
}

/// An n × m View (any layout) as a row-major vector.
template <class T>
std::vector<T> rowMajor(const View2<T>& v) {
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), v);
  std::vector<T> out(h.extent(0) * h.extent(1));
  for (size_t i = 0; i < h.extent(0); ++i)
    for (size_t j = 0; j < h.extent(1); ++j) out[i * h.extent(1) + j] = h(i, j);
  return out;
}

}  // namespace shearjam
