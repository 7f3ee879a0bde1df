#pragma once
/// \file Coloring.hpp
/// Greedy distance-1 coloring of the neighbor graph: particles of one color share no neighbor
/// entry, so a Gauss–Seidel sweep or an incomplete factorization can treat a whole color in
/// parallel. Computed on the host once per neighbor-list build (deterministic: index order).
#include <algorithm>

#include "NeighborList.hpp"

namespace shearjam {

using HostInts = Kokkos::View<int*, HostSpace>;

struct ColorClasses {
  HostInts start;       ///< host: color c holds items[start(c), start(c+1))
  View1<int> items;     ///< particles, color by color, by ascending x within a color
  View1<int> color;     ///< color of each particle
  View1<int> position;  ///< where each particle stands in items

  int count() const { return start.extent(0) > 0 ? static_cast<int>(start.extent(0)) - 1 : 0; }
};

/// Each particle takes the smallest color none of its lower-indexed neighbors holds. Within a
/// color the particles are ordered by x, so that a thread's share of every color lies in one
/// slab of the box: the partners it reads were then mostly written by the same thread (across
/// cores each such read is a cache-line transfer, which made 2 threads slower than 1).
inline ColorClasses greedyColoring(const NeighborList& list, const Positions& x) {
  const int N = static_cast<int>(x.extent(0));
  const auto hx = Kokkos::create_mirror_view_and_copy(HostSpace(), x);
  const auto offsets = Kokkos::create_mirror_view_and_copy(HostSpace(), list.offsets);
  const auto nbr = Kokkos::create_mirror_view_and_copy(HostSpace(), list.neighbors);
  int maxDegree = 0;
  for (int i = 0; i < N; ++i) maxDegree = std::max(maxDegree, offsets(i + 1) - offsets(i));
  HostInts color("ColorClasses::color", N), seenBy("ColorClasses::seenBy", maxDegree + 1);
  Kokkos::deep_copy(color, -1);
  Kokkos::deep_copy(seenBy, -1);
  int colors = 0;
  for (int i = 0; i < N; ++i) {
    for (int k = offsets(i); k < offsets(i + 1); ++k) {
      const int c = color(nbr(k));
      if (c >= 0 && c <= maxDegree) seenBy(c) = i;
    }
    int c = 0;
    while (seenBy(c) == i) ++c;  // at most degree + 1 colors
    color(i) = c;
    colors = std::max(colors, c + 1);
  }
  ColorClasses out;
  out.start = HostInts("ColorClasses::start", colors + 1);
  for (int i = 0; i < N; ++i) ++out.start(color(i) + 1);
  for (int c = 0; c < colors; ++c) out.start(c + 1) += out.start(c);
  HostInts fill("ColorClasses::fill", colors), items("ColorClasses::items", N);
  for (int c = 0; c < colors; ++c) fill(c) = out.start(c);
  for (int i = 0; i < N; ++i) items(fill(color(i))++) = i;
  for (int c = 0; c < colors; ++c)  // stable, ties by index: deterministic
    std::stable_sort(items.data() + out.start(c), items.data() + out.start(c + 1),
                     [&](int i, int j) { return hx(i, 0) < hx(j, 0); });
  HostInts position("ColorClasses::position", N);
  for (int n = 0; n < N; ++n) position(items(n)) = n;
  out.position = View1<int>("ColorClasses::position", N);
  out.items = View1<int>("ColorClasses::items", N);
  out.color = View1<int>("ColorClasses::color", N);
  Kokkos::deep_copy(out.position, position);
  Kokkos::deep_copy(out.items, items);
  Kokkos::deep_copy(out.color, color);
  return out;
}

}  // namespace shearjam
