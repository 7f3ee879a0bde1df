// SPDX-License-Identifier: BSD-3-Clause
#include "sim/Configuration.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "physics/Packing.hpp"

namespace shearjam {

Configuration allocateConfiguration(int N) {
  Configuration c;
  c.x = Positions("Configuration::x", N);
  c.radius = View1<double>("Configuration::radius", N);
  return c;
}

namespace {
constexpr double kFourPiOver3 = 4.18879020478639098;

}  // namespace

Configuration generatePacking(const Params::System& s, double tolerance) {
  const int N = static_cast<int>(s.N);
  const double r3 = s.size_ratio * s.size_ratio * s.size_ratio;
  // n_s / (n_s + n_l r³) = small_volume_fraction
  const double fSmall =
      s.small_volume_fraction * r3 / (s.small_volume_fraction * r3 + (1 - s.small_volume_fraction));
  const int nSmall = static_cast<int>(std::lround(fSmall * N));
  Configuration c = allocateConfiguration(N);
  auto ha = Kokkos::create_mirror_view(c.radius);
  auto hx = Kokkos::create_mirror_view(c.x);
  double solid = 0;
  for (int i = 0; i < N; ++i) {
    ha(i) = i < nSmall ? 1.0 : s.size_ratio;
    solid += kFourPiOver3 * ha(i) * ha(i) * ha(i);
  }
  const double L = std::cbrt(solid / s.phi);
  c.box = Box{L, L, L, 0};
  std::mt19937_64 rng(static_cast<std::uint64_t>(s.seed));
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < N; ++i)
    for (int d = 0; d < 3; ++d) hx(i, d) = u(rng) * L;
  Kokkos::deep_copy(c.x, hx);
  // Numbered cell by cell (the labels of a new packing are arbitrary): the pair kernels of the
  // compression and of the run then read neighbors close in memory (perf/NOTES.md, ninth session).
  c = sortedByCell(c, 2 * std::max(1.0, s.size_ratio));

  // Compress: radii grow from φ0 to φ in stages; each stage relaxes its overlaps.
  View1<double> scaled("Configuration::scaledRadius", N);
  Positions moved("Configuration::moved", N);
  NeighborList list;
  PairGeometries geom;
  const double phi0 = std::min(s.phi, 0.3);
  const int stages = s.phi > phi0 ? 30 : 1;
  const double skin = 0.4, maxStep = 0.05;
  for (int stage = 1; stage <= stages; ++stage) {
    const double phi = phi0 * std::pow(s.phi / phi0, static_cast<double>(stage) / stages);
    const double scale = std::cbrt(phi / s.phi);
    auto a = c.radius;
    Kokkos::parallel_for(
        "Configuration::scale", RangePolicy(0, N),
        KOKKOS_LAMBDA(const int i) { scaled(i) = scale * a(i); });
    const double tol = stage == stages ? tolerance : 10 * tolerance;
    double worst = 1;
    for (int sweep = 0; worst > tol; ++sweep) {
      if (sweep % 4 == 0)
        buildNeighborList(c.box, c.x, scaled, 0, skin, list);  // ≤ 4·maxStep moved
      computePairGeometry(c.box, c.x, scaled, list, geom);
      worst = relaxOverlaps(c.box, c.x, list, geom, maxStep, moved);
      if (sweep > 200000)
        throw std::runtime_error(fmt::format(
            "system.phi = {}: the packing generator could not remove overlaps (largest {:.2e} a at "
            "phi = {:.4f}); lower phi",
            s.phi, worst, phi));
    }
  }
  return c;
}

Configuration sortedByCell(const Configuration& c, double width) {
  const auto hx = Kokkos::create_mirror_view_and_copy(HostSpace(), c.x);
  const int N = static_cast<int>(hx.extent(0));
  const double L[3] = {c.box.Lx, c.box.Ly, c.box.Lz};
  int n[3];
  for (int d = 0; d < 3; ++d) n[d] = std::max(1, static_cast<int>(L[d] / width));
  std::vector<long> key(N);
  for (int i = 0; i < N; ++i) {
    int cell[3];
    for (int d = 0; d < 3; ++d)
      cell[d] = std::clamp(static_cast<int>(hx(i, d) / L[d] * n[d]), 0, n[d] - 1);
    key[i] = (static_cast<long>(cell[2]) * n[1] + cell[1]) * n[0] + cell[0];
  }
  std::vector<int> order(N);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int i, int j) { return key[i] < key[j]; });
  return permuted(c, order);
}

Configuration permuted(const Configuration& c, const std::vector<int>& order) {
  const auto hx = Kokkos::create_mirror_view_and_copy(HostSpace(), c.x);
  const auto ha = Kokkos::create_mirror_view_and_copy(HostSpace(), c.radius);
  const int N = static_cast<int>(order.size());
  Configuration s = allocateConfiguration(N);
  s.box = c.box, s.strain = c.strain;
  auto sx = Kokkos::create_mirror_view(s.x);
  auto sa = Kokkos::create_mirror_view(s.radius);
  for (int m = 0; m < N; ++m) {
    for (int d = 0; d < 3; ++d) sx(m, d) = hx(order[m], d);
    sa(m) = ha(order[m]);
  }
  Kokkos::deep_copy(s.x, sx);
  Kokkos::deep_copy(s.radius, sa);
  return s;
}

double largestOverlap(const Configuration& c) {
  NeighborList list;
  PairGeometries geom;
  buildNeighborList(c.box, c.x, c.radius, 0, 0.5, list);
  computePairGeometry(c.box, c.x, c.radius, list, geom);
  double worst = -1e300;
  Kokkos::parallel_reduce(
      "Configuration::largestOverlap", RangePolicy(0, list.pairs),
      KOKKOS_LAMBDA(const int k, double& w) { w = math::max(w, -geom(k).h); },
      Kokkos::Max<double>(worst));
  return worst;
}

void seededHistory(const std::vector<ContactSeed>& seeds, int N, NeighborList& list,
                   ContactStates& states) {
  std::vector<ContactSeed> sorted = seeds;
  std::sort(sorted.begin(), sorted.end(), [](const ContactSeed& a, const ContactSeed& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  const int pairs = static_cast<int>(sorted.size());
  list.offsets = View1<int>("Simulation::seedOffsets", N + 1);
  list.neighbors = View1<int>("Simulation::seedNeighbors", pairs);
  list.pairs = pairs;
  states = ContactStates("Simulation::seedStates", pairs);
  auto offsets = Kokkos::create_mirror_view(list.offsets);
  auto neighbors = Kokkos::create_mirror_view(list.neighbors);
  auto state = Kokkos::create_mirror_view(states);
  for (int i = 0; i <= N; ++i) offsets(i) = 0;
  for (int k = 0; k < pairs; ++k) {
    ++offsets(sorted[k].i + 1);
    neighbors(k) = sorted[k].j;
    state(k).xi = sorted[k].xi, state(k).psi = sorted[k].psi;
    state(k).flags = ContactState::kActive;
  }
  for (int i = 0; i < N; ++i) offsets(i + 1) += offsets(i);
  Kokkos::deep_copy(list.offsets, offsets);
  Kokkos::deep_copy(list.neighbors, neighbors);
  Kokkos::deep_copy(states, state);
}

}  // namespace shearjam
