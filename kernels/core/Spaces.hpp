// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Spaces.hpp
/// The single execution/memory-space alias header: every kernel and View uses these names.
#include <Kokkos_Core.hpp>
#include <Kokkos_ScatterView.hpp>

namespace shearjam {

using ExecSpace = Kokkos::DefaultExecutionSpace;
using MemSpace = ExecSpace::memory_space;
using DeviceType = Kokkos::Device<ExecSpace, MemSpace>;
using HostSpace = Kokkos::HostSpace;

/// Range policy on our execution space (spelled out: no CTAD, which picks the wrong space on 3.4).
using RangePolicy = Kokkos::RangePolicy<ExecSpace>;

/// 1D and 2D device Views (LayoutLeft for multi-vectors: column k is one right-hand side).
template <class T>
using View1 = Kokkos::View<T*, MemSpace>;
template <class T>
using View2 = Kokkos::View<T**, Kokkos::LayoutLeft, MemSpace>;
template <class T, int N>
using ViewN = Kokkos::View<T* [N], MemSpace>;

/// Scatter-add through one alias (duplicated on host threads, atomic on GPUs: Kokkos decides).
template <class ViewType>
using ScatterAdd =
    Kokkos::Experimental::ScatterView<typename ViewType::data_type, typename ViewType::array_layout,
                                      ExecSpace, Kokkos::Experimental::ScatterSum>;

}  // namespace shearjam
