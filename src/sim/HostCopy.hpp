// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file HostCopy.hpp
/// Host copies of device Views as plain vectors, and back (for files and checkpoints).
#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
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

/// The inverse of toHostVector: `data` into v, which must hold as many values (`what` names
/// them in the error).
template <class V>
void fromHost(const std::vector<typename V::value_type>& data, const V& v, const char* what) {
  if (data.size() != v.size())
    throw std::runtime_error(
        fmt::format("state: {} holds {} values, expected {}", what, data.size(), v.size()));
  auto h = Kokkos::create_mirror_view(v);
  std::copy(data.begin(), data.end(), h.data());
  Kokkos::deep_copy(v, h);
}

}  // namespace shearjam
