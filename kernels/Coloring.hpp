#pragma once
/// \file Coloring.hpp
/// Greedy distance-1 coloring of the neighbor graph: particles of one color share no neighbor
/// entry, so a Gauss–Seidel sweep or an incomplete factorization can treat a whole color in
/// parallel. Computed on the host once per neighbor-list build (deterministic: index order).
#include <algorithm>
#include <vector>

#include "NeighborList.hpp"

namespace shearjam {

struct ColorClasses {
  std::vector<int> start;  ///< host: color c holds items[start[c], start[c+1])
  View1<int> items;        ///< particles, color by color, by ascending x within a color
  View1<int> color;        ///< color of each particle
  View1<int> position;     ///< where each particle stands in items

  int count() const { return static_cast<int>(start.size()) - 1; }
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
  std::vector<int> color(static_cast<size_t>(N), -1), seenBy;
  int colors = 0;
  for (int i = 0; i < N; ++i) {
    seenBy.resize(static_cast<size_t>(offsets(i + 1) - offsets(i)) + 1, -1);
    std::fill(seenBy.begin(), seenBy.end(), -1);
    for (int k = offsets(i); k < offsets(i + 1); ++k) {
      const int c = color[static_cast<size_t>(nbr(k))];
      if (c >= 0 && c < static_cast<int>(seenBy.size())) seenBy[static_cast<size_t>(c)] = i;
    }
    int c = 0;
    while (seenBy[static_cast<size_t>(c)] == i) ++c;  // at most degree + 1 colors
    color[static_cast<size_t>(i)] = c;
    colors = std::max(colors, c + 1);
  }
  ColorClasses out;
  out.start.assign(static_cast<size_t>(colors) + 1, 0);
  for (int c : color) ++out.start[static_cast<size_t>(c) + 1];
  for (int c = 0; c < colors; ++c) out.start[c + 1] += out.start[c];
  std::vector<int> fill(out.start.begin(), out.start.end() - 1);
  auto items = Kokkos::View<int*, HostSpace>("ColorClasses::items", N);
  auto colorOf = Kokkos::View<int*, HostSpace>("ColorClasses::color", N);
  for (int i = 0; i < N; ++i) {
    items(fill[static_cast<size_t>(color[i])]++) = i;
    colorOf(i) = color[static_cast<size_t>(i)];
  }
  for (int c = 0; c < colors; ++c)  // stable, ties by index: deterministic
    std::stable_sort(items.data() + out.start[c], items.data() + out.start[c + 1],
                     [&](int i, int j) { return hx(i, 0) < hx(j, 0); });
  auto position = Kokkos::View<int*, HostSpace>("ColorClasses::position", N);
  for (int n = 0; n < N; ++n) position(items(n)) = n;
  out.position = View1<int>("ColorClasses::position", N);
  Kokkos::deep_copy(out.position, position);
  out.items = View1<int>("ColorClasses::items", N);
  out.color = View1<int>("ColorClasses::color", N);
  Kokkos::deep_copy(out.items, items);
  Kokkos::deep_copy(out.color, colorOf);
  return out;
}

}  // namespace shearjam
