// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file NeighborList.hpp
/// Lees–Edwards-aware cell list and full CSR neighbor list (count → scan → fill), deterministic:
/// each row lists its neighbors in a fixed order whatever the thread count.
#include "core/Box.hpp"
#include "core/CountsToOffsets.hpp"
#include "core/Spaces.hpp"

namespace shearjam {

using Positions = Kokkos::View<double* [3], MemSpace>;

/// Full neighbor list: row i holds every j with |r_ij| < a_i + a_j + hcut_ij + skin, where
/// hcut_ij = ξ_max (a_i + a_j)/2 (the lubrication range), so each particle owns its row.
struct NeighborList {
  View1<int> offsets;    ///< N+1 row starts
  View1<int> neighbors;  ///< column indices, row by row
  int pairs = 0;         ///< entries (twice the number of pairs)
};

/// Uniform cells of width ≥ the largest cutoff; particles sorted into cells by index.
struct CellGrid {
  int n[3] = {1, 1, 1};
  double width[3] = {1, 1, 1};
  View1<int> cellStart;  ///< ncell+1
  View1<int> cellItems;  ///< particle indices, cell by cell, ascending within a cell
};

namespace detail {

KOKKOS_INLINE_FUNCTION int cellCoord(double x, double w, int n) {
  int c = static_cast<int>(x / w);
  return c < 0 ? 0 : (c >= n ? n - 1 : c);
}
KOKKOS_INLINE_FUNCTION int modulo(int a, int n) {
  return ((a % n) + n) % n;
}

/// Calls f(j) for every particle j in the cells that can hold a neighbor of a point r within rc.
/// Dimensions with fewer than 3 cells are scanned whole (no cell visited twice).
template <class F>
KOKKOS_INLINE_FUNCTION void forEachCandidate(const CellGrid& g, const Box& box, const Vec3& r,
                                             double rc, const F& f) {
  const int cy = cellCoord(r.y, g.width[1], g.n[1]);
  const int cz = cellCoord(r.z, g.width[2], g.n[2]);
  const bool yNear = g.n[1] >= 3, zNear = g.n[2] >= 3;
  const int yCount = yNear ? 3 : g.n[1], zCount = zNear ? 3 : g.n[2];
  for (int a = 0; a < yCount; ++a) {
    const int yRaw = yNear ? cy - 1 + a : a;
    const int iy = modulo(yRaw, g.n[1]);
    // Crossing the y boundary shifts x images by the Lees–Edwards offset.
    double xc = r.x;
    bool xAll = g.n[0] < 3 || !yNear;
    if (yRaw < 0) xc += box.offset;
    if (yRaw >= g.n[1]) xc -= box.offset;
    int x0 = static_cast<int>(math::floor((xc - rc) / g.width[0]));
    int x1 = static_cast<int>(math::floor((xc + rc) / g.width[0]));
    if (x1 - x0 + 1 >= g.n[0]) xAll = true;
    if (xAll) x0 = 0, x1 = g.n[0] - 1;
    for (int b = 0; b < zCount; ++b) {
      const int iz = modulo(zNear ? cz - 1 + b : b, g.n[2]);
      for (int xr = x0; xr <= x1; ++xr) {
        const int ix = modulo(xr, g.n[0]);
        const int cell = (ix * g.n[1] + iy) * g.n[2] + iz;
        for (int k = g.cellStart(cell); k < g.cellStart(cell + 1); ++k) f(g.cellItems(k));
      }
    }
  }
}

}  // namespace detail

/// Bins positions into cells of width ≥ rc (the box must be at least 2 rc wide in every direction).
inline void buildCellGrid(const Box& box, const Positions& x, double rc, CellGrid& g) {
  const int N = static_cast<int>(x.extent(0));
  const double L[3] = {box.Lx, box.Ly, box.Lz};
  for (int d = 0; d < 3; ++d) {
    g.n[d] = static_cast<int>(L[d] / rc);
    if (g.n[d] < 1) g.n[d] = 1;
    g.width[d] = L[d] / g.n[d];
  }
  const int ncell = g.n[0] * g.n[1] * g.n[2];
  const CellGrid grid = g;  // capture the sizes by value
  View1<int> cellOf("CellGrid::cellOf", N);
  View1<int> counts("CellGrid::counts", ncell + 1);
  Kokkos::parallel_for(
      "CellGrid::bin", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
        const int ix = detail::cellCoord(x(i, 0), grid.width[0], grid.n[0]);
        const int iy = detail::cellCoord(x(i, 1), grid.width[1], grid.n[1]);
        const int iz = detail::cellCoord(x(i, 2), grid.width[2], grid.n[2]);
        const int c = (ix * grid.n[1] + iy) * grid.n[2] + iz;
        cellOf(i) = c;
        Kokkos::atomic_add(&counts(c), 1);
      });
  g.cellStart = View1<int>("CellGrid::cellStart", ncell + 1);
  auto start = g.cellStart;
  Kokkos::parallel_scan(
      "CellGrid::scan", RangePolicy(0, ncell + 1),
      KOKKOS_LAMBDA(const int c, int& sum, const bool final) {
        if (final) start(c) = sum;
        sum += counts(c);
      });
  g.cellItems = View1<int>("CellGrid::cellItems", N);
  auto items = g.cellItems;
  View1<int> fill("CellGrid::fill", ncell);
  Kokkos::parallel_for(
      "CellGrid::fill", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
        const int c = cellOf(i);
        items(start(c) + Kokkos::atomic_fetch_add(&fill(c), 1)) = i;
      });
  // Sort each cell by particle index: the fill order above depends on thread timing.
  Kokkos::parallel_for(
      "CellGrid::sortCells", RangePolicy(0, ncell), KOKKOS_LAMBDA(const int c) {
        for (int k = start(c) + 1; k < start(c + 1); ++k) {
          const int v = items(k);
          int m = k - 1;
          while (m >= start(c) && items(m) > v) {
            items(m + 1) = items(m);
            --m;
          }
          items(m + 1) = v;
        }
      });
}

/// Full neighbor list within a_i + a_j + hcut_ij + skin, hcut_ij = lubCutoff (a_i + a_j)/2.
inline void buildNeighborList(const Box& box, const Positions& x, const View1<double>& radius,
                              double lubCutoff, double skin, NeighborList& list) {
  const int N = static_cast<int>(x.extent(0));
  double aMax = 0;
  Kokkos::parallel_reduce(
      "NeighborList::maxRadius", RangePolicy(0, N),
      KOKKOS_LAMBDA(const int i, double& m) { m = math::max(m, radius(i)); },
      Kokkos::Max<double>(aMax));
  const double rc = 2 * aMax * (1 + 0.5 * lubCutoff) + skin;
  CellGrid grid;
  buildCellGrid(box, x, rc, grid);
  auto within = KOKKOS_LAMBDA(const int i, const int j) {
    if (i == j) return false;
    const Vec3 ri{x(i, 0), x(i, 1), x(i, 2)}, rj{x(j, 0), x(j, 1), x(j, 2)};
    const double sum = radius(i) + radius(j);
    const double cut = sum * (1 + 0.5 * lubCutoff) + skin;
    const Vec3 d = box.separation(ri, rj);
    return dot(d, d) < cut * cut;
  };
  list.offsets = View1<int>("NeighborList::offsets", N + 1);
  auto offsets = list.offsets;
  Kokkos::parallel_for(
      "NeighborList::count", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
        int count = 0;
        detail::forEachCandidate(grid, box, Vec3{x(i, 0), x(i, 1), x(i, 2)}, rc,
                                 [&](const int j) { count += within(i, j) ? 1 : 0; });
        offsets(i + 1) = count;
      });
  list.pairs = countsToOffsets(offsets, N);
  list.neighbors = View1<int>("NeighborList::neighbors", list.pairs);
  auto nbr = list.neighbors;
  Kokkos::parallel_for(
      "NeighborList::fill", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
        int k = offsets(i);
        detail::forEachCandidate(grid, box, Vec3{x(i, 0), x(i, 1), x(i, 2)}, rc, [&](const int j) {
          if (within(i, j)) nbr(k++) = j;
        });
      });
}

}  // namespace shearjam
