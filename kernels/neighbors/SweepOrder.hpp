// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file SweepOrder.hpp
/// The order in which a Gauss–Seidel sweep or an incomplete factorization visits the particles
/// (j precedes i iff position(j) < position(i)), as classes of positions:
///  - first `domains` classes: the interiors of contiguous pieces of a breadth-first order of
///    the neighbor graph (particles none of whose neighbors lies in another piece). No two
///    interiors touch, so they are swept in parallel, each one sequentially (host threads:
///    no barrier and no cache line passed between cores inside a sweep);
///  - then colors (greedy distance-1 coloring) of the rest, the interface: a color's particles
///    share no neighbor entry and are treated in parallel, the colors one after the other.
/// With domains = 0 everything is colored (GPUs); with one domain everything is sequential.
/// A pipelined order (pipelinedOrdering) has the same pieces without an interface: every
/// piece, whole, is swept by its own thread at once with the others (SweepPipeline.hpp).
/// Every coupling is kept: this is one ordering of the whole matrix, j before i iff
/// rank(j) < rank(i) (positions). Computed on the host from the neighbor list alone (a restarted
/// run, which restores the list, gets the same order).
#include <algorithm>

#include "neighbors/NeighborList.hpp"

namespace shearjam {

using HostInts = Kokkos::View<int*, HostSpace>;

struct SweepOrder {
  int domains = 0;         ///< leading classes that are sequential domain interiors
  bool pipelined = false;  ///< the domains are all the classes, swept at once
  HostInts start;          ///< host: class c holds positions [start(c), start(c+1))
  View1<int> items;        ///< the particle at each position
  View1<int> position;     ///< where each particle stands in items
  /// Each position's place in the sequential sweep the order amounts to: the position itself,
  /// except in a pipelined order, whose domains interleave by their progress (a row of domain d
  /// at local index k stands at (k + ½)/size(d), ties by d).
  View1<int> rank;

  int count() const { return start.extent(0) > 0 ? static_cast<int>(start.extent(0)) - 1 : 0; }
};

namespace detail {

/// Greedy colors of the particles with in(i) != 0 (in index order, each the smallest color
/// none of its already colored neighbors in the set holds); returns the number of colors.
// Hand-written: KokkosGraph SERIAL = these colors, as fast; VB 2x slower, not repeatable (NOTES).
template <class Offsets, class Neighbors>
int greedyColors(const Offsets& offsets, const Neighbors& nbr, const HostInts& in,
                 const HostInts& color) {
  const int N = static_cast<int>(in.extent(0));
  int maxDegree = 0;
  for (int i = 0; i < N; ++i) maxDegree = std::max(maxDegree, offsets(i + 1) - offsets(i));
  HostInts seenBy("SweepOrder::seenBy", maxDegree + 1);
  Kokkos::deep_copy(color, -1);
  Kokkos::deep_copy(seenBy, -1);
  int colors = 0;
  for (int i = 0; i < N; ++i) {
    if (!in(i)) continue;
    for (int k = offsets(i); k < offsets(i + 1); ++k) {
      const int c = color(nbr(k));
      if (c >= 0 && c <= maxDegree) seenBy(c) = i;
    }
    int c = 0;
    while (seenBy(c) == i) ++c;  // at most degree + 1 colors
    color(i) = c;
    colors = std::max(colors, c + 1);
  }
  return colors;
}

/// Appends the particles of color 0, 1, ... (ascending index) to items at positions from
/// `fill` on, one class each, class c's end recorded in start(first + c + 1).
inline void appendColors(const HostInts& color, int colors, const HostInts& items, int fill,
                         const HostInts& start, int first) {
  const int N = static_cast<int>(color.extent(0));
  for (int c = 0; c < colors; ++c) {
    for (int i = 0; i < N; ++i)
      if (color(i) == c) items(fill++) = i;
    start(first + c + 1) = fill;
  }
}

/// The device views of an order whose items and class starts are filled in. Ranks: the
/// positions, or, pipelined, the positions sorted by ((k + ½)/size(d), d), compared exactly as
/// (2k + 1)·size(d') against (2k' + 1)·size(d).
inline SweepOrder finishOrder(int domains, bool pipelined, const HostInts& items,
                              const HostInts& start) {
  const int N = static_cast<int>(items.extent(0));
  SweepOrder out;
  out.domains = domains;
  out.pipelined = pipelined;
  out.start = start;
  HostInts position("SweepOrder::position", N), rank("SweepOrder::rank", N);
  for (int n = 0; n < N; ++n) position(items(n)) = n;
  HostInts byRank("SweepOrder::byRank", N), domainOf("SweepOrder::domainOf", N);
  for (int c = 0; c < out.count(); ++c)
    for (int n = start(c); n < start(c + 1); ++n) domainOf(n) = c;
  for (int n = 0; n < N; ++n) byRank(n) = n;
  if (pipelined) {
    const auto earlier = [&](int m, int n) {
      const int dm = domainOf(m), dn = domainOf(n);
      const long long km = m - start(dm), kn = n - start(dn);
      const long long lhs = (2 * km + 1) * (start(dn + 1) - start(dn));
      const long long rhs = (2 * kn + 1) * (start(dm + 1) - start(dm));
      return lhs < rhs || (lhs == rhs && dm < dn);
    };
    std::sort(byRank.data(), byRank.data() + N, earlier);
  }
  for (int r = 0; r < N; ++r) rank(byRank(r)) = r;
  out.items = View1<int>("SweepOrder::items", N);
  out.position = View1<int>("SweepOrder::position", N);
  out.rank = View1<int>("SweepOrder::rank", N);
  Kokkos::deep_copy(out.items, items);
  Kokkos::deep_copy(out.position, position);
  Kokkos::deep_copy(out.rank, rank);
  return out;
}

/// The particles in breadth-first order of the neighbor graph: from particle 0, then from the
/// lowest unvisited index for each further component.
template <class Offsets, class Neighbors>
HostInts breadthFirst(const Offsets& offsets, const Neighbors& nbr, int N) {
  HostInts bfs("SweepOrder::bfs", N), seen("SweepOrder::seen", N);
  int head = 0, tail = 0;
  for (int seed = 0; seed < N; ++seed) {
    if (seen(seed)) continue;
    seen(seed) = 1, bfs(tail++) = seed;
    while (head < tail) {
      const int i = bfs(head++);
      for (int k = offsets(i); k < offsets(i + 1); ++k)
        if (!seen(nbr(k))) seen(nbr(k)) = 1, bfs(tail++) = nbr(k);
    }
  }
  return bfs;
}

}  // namespace detail

/// Every particle colored (no domains).
inline SweepOrder greedyColoring(const NeighborList& list, int N) {
  const auto offsets = Kokkos::create_mirror_view_and_copy(HostSpace(), list.offsets);
  const auto nbr = Kokkos::create_mirror_view_and_copy(HostSpace(), list.neighbors);
  HostInts all("SweepOrder::all", N), color("SweepOrder::color", N), items("SweepOrder::items", N);
  Kokkos::deep_copy(all, 1);
  const int colors = detail::greedyColors(offsets, nbr, all, color);
  HostInts start("SweepOrder::start", colors + 1);
  detail::appendColors(color, colors, items, 0, start, 0);
  return detail::finishOrder(0, false, items, start);
}

/// `domains` interiors (the breadth-first order cut into equal pieces: a breadth-first front
/// is compact, so the pieces are), then the colored interface.
inline SweepOrder domainOrdering(const NeighborList& list, int N, int domains) {
  const auto offsets = Kokkos::create_mirror_view_and_copy(HostSpace(), list.offsets);
  const auto nbr = Kokkos::create_mirror_view_and_copy(HostSpace(), list.neighbors);
  const HostInts bfs = detail::breadthFirst(offsets, nbr, N);
  const int D = std::max(1, std::min(domains, N));
  HostInts domain("SweepOrder::domain", N), interface("SweepOrder::interface", N);
  for (int n = 0; n < N; ++n) domain(bfs(n)) = static_cast<int>(static_cast<long>(n) * D / N);
  for (int i = 0; i < N; ++i)
    for (int k = offsets(i); k < offsets(i + 1); ++k)
      if (domain(nbr(k)) != domain(i)) interface(i) = 1;
  HostInts items("SweepOrder::items", N), color("SweepOrder::color", N);
  const int colors = detail::greedyColors(offsets, nbr, interface, color);
  HostInts start("SweepOrder::start", D + colors + 1);
  int fill = 0;
  for (int d = 0; d < D; ++d) {
    for (int n = 0; n < N; ++n)
      if (domain(bfs(n)) == d && !interface(bfs(n))) items(fill++) = bfs(n);
    start(d + 1) = fill;
  }
  detail::appendColors(color, colors, items, fill, start, D);
  return detail::finishOrder(D, false, items, start);
}

/// The breadth-first order cut into `domains` pieces of equal work, each a domain, with no
/// interface: a breadth-first level touches only the levels next to it, so a piece's partners
/// in the other pieces lie near its ends, where the ranks interleave them (SweepPipeline.hpp).
/// A row's work is taken as its neighbor entries plus kRowWork (the row's own terms).
inline SweepOrder pipelinedOrdering(const NeighborList& list, int N, int domains) {
  constexpr long kRowWork = 4;
  const auto offsets = Kokkos::create_mirror_view_and_copy(HostSpace(), list.offsets);
  const auto nbr = Kokkos::create_mirror_view_and_copy(HostSpace(), list.neighbors);
  const HostInts items = detail::breadthFirst(offsets, nbr, N);
  const int D = std::max(1, std::min(domains, N));
  const long total = offsets(N) + kRowWork * N;
  HostInts start("SweepOrder::start", D + 1);
  long work = 0;
  for (int n = 0, d = 1; n < N && d < D; ++n) {
    work += offsets(items(n) + 1) - offsets(items(n)) + kRowWork;
    for (; d < D && work * D >= total * d; ++d) start(d) = n + 1;
  }
  start(D) = N;
  return detail::finishOrder(D, true, items, start);
}

}  // namespace shearjam
