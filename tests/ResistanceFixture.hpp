// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A random suspension with its resistance operator, a brute-force dense R, random columns:
// shared by the operator and preconditioner tests.
#include <random>
#include <vector>

#include "TestSystems.hpp"
#include "physics/ResistanceOperator.hpp"

namespace shearjam::test {
struct Fixture {
  HostSystem sys;
  ResistanceOperator op;
  PairGeometries geom;
  int n = 0;
  explicit Fixture(int N, double phi = 0.3) : sys(randomSystem(N, phi, 0.6, 21, 0.002)) {
    op.radius = sys.radius;
    op.sixPiEta = 1.0;
    buildNeighborList(sys.box, sys.x, sys.radius, 0.5, 0.2, op.list);
    computePairGeometry(sys.box, sys.x, sys.radius, op.list, geom);
    op.update(geom, 0.5, 1e-3);
    n = op.rows();
  }
  // Dense R by brute force over all pairs (independent of the neighbor list and apply()).
  std::vector<double> dense() const {
    auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), sys.x);
    auto a = Kokkos::create_mirror_view_and_copy(HostSpace(), sys.radius);
    const int N = n / 6;
    std::vector<double> R(n * n, 0.0);
    auto at = [&](int r, int c) -> double& { return R[r * n + c]; };
    for (int i = 0; i < N; ++i) {
      for (int q = 0; q < 3; ++q) at(6 * i + q, 6 * i + q) += a(i);
      for (int q = 3; q < 6; ++q) at(6 * i + q, 6 * i + q) += 4.0 / 3 * a(i) * a(i) * a(i);
      for (int j = 0; j < N; ++j) {
        if (j == i) continue;
        const Vec3 rij =
            sys.box.separation(Vec3{x(i, 0), x(i, 1), x(i, 2)}, Vec3{x(j, 0), x(j, 1), x(j, 2)});
        const double dist = norm(rij);
        const PairResistance p =
            pairResistance(a(i), a(j), rij * (-1 / dist), dist - a(i) - a(j), 1.0, 0.5, 1e-3);
        // Column by column: the response of row i to unit motions of i and j.
        for (int c = 0; c < 12; ++c) {
          double e[12] = {};
          e[c] = 1;
          const Vec3 Ui{e[0], e[1], e[2]}, Wi{e[3], e[4], e[5]}, Uj{e[6], e[7], e[8]},
              Wj{e[9], e[10], e[11]};
          Vec3 f, t;
          p.apply(Ui - Uj, Wi, Wj, f, t);
          const int col = c < 6 ? 6 * i + c : 6 * j + c - 6;
          const double v[6] = {f.x, f.y, f.z, t.x, t.y, t.z};
          for (int q = 0; q < 6; ++q) at(6 * i + q, col) += v[q];
        }
      }
    }
    return R;
  }
};

/// |R x − b| / |b| of column c, computed independently of the solver.
inline double relativeResidual(const ResistanceOperator& op, const View2<double>& x,
                               const View2<double>& b, int c) {
  View2<double> r("test::Rx", x.extent(0), x.extent(1));
  op.apply(x, r);
  auto hb = Kokkos::create_mirror_view_and_copy(HostSpace(), b);
  auto hr = Kokkos::create_mirror_view_and_copy(HostSpace(), r);
  double num = 0, den = 0;
  for (size_t k = 0; k < hb.extent(0); ++k)
    num += (hr(k, c) - hb(k, c)) * (hr(k, c) - hb(k, c)), den += hb(k, c) * hb(k, c);
  return std::sqrt(num / den);
}

inline View2<double> randomColumns(int n, int ncol, unsigned seed) {
  View2<double> v("test::v", n, ncol);
  auto h = Kokkos::create_mirror_view(v);
  std::mt19937_64 g(seed);
  std::normal_distribution<double> d;
  for (int c = 0; c < ncol; ++c)
    for (int i = 0; i < n; ++i) h(i, c) = d(g);
  Kokkos::deep_copy(v, h);
  return v;
}

}  // namespace shearjam::test
