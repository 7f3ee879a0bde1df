// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Small random systems shared by the tests (host-built, copied to device Views).
#include <random>
#include <string>
#include <vector>

#include "config/Params.hpp"
#include "neighbors/NeighborList.hpp"
#include "sim/Configuration.hpp"

namespace shearjam::test {

/// Steps of `method` (Euler or midpoint) under the displacement rule at its default
/// disp_max: what a test written before rkc became the default ran with.
inline void displacementSteps(Params& p, choice::Method method = choice::Method::Euler) {
  p.integrator.method = method;
  p.integrator.step = choice::StepRule::Displacement;
  p.integrator.disp_max = Params::Integrator::kDisplacementRuleMax;
}

/// A frictional (μs = 1, μr = 0.5) suspension of N particles at φ under imposed stress σ/σ0 = 10.
inline Params frictionalStressParams(int N, double phi) {
  Params p;
  p.system.N = N;
  p.system.phi = phi;
  p.shear.control = choice::Control::Stress;
  p.shear.stress = 10;
  p.physics.mu_s = 1;
  p.physics.mu_r = 0.5;
  return p;
}

/// Spheres of one radius at `centres` in a cubic box of side L.
inline Configuration spheres(const std::vector<Vec3>& centres, double radius, double L) {
  const int n = static_cast<int>(centres.size());
  Configuration c;
  c.box = Box{L, L, L, 0};
  c.x = Positions("test::x", n);
  c.radius = View1<double>("test::radius", n);
  auto hx = Kokkos::create_mirror_view(c.x);
  for (int i = 0; i < n; ++i)
    hx(i, 0) = centres[i].x, hx(i, 1) = centres[i].y, hx(i, 2) = centres[i].z;
  Kokkos::deep_copy(c.x, hx);
  Kokkos::deep_copy(c.radius, radius);
  return c;
}

struct HostSystem {
  Box box;
  Positions x;
  View1<double> radius;
};

/// N bidisperse spheres (radii 1 and 1.4) placed by rejection at volume fraction phi (≤ 0.35),
/// with a minimum gap minGap; box offset set from the strain.
inline HostSystem randomSystem(int N, double phi, double strain, unsigned seed,
                               double minGap = 0.01) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> a(N);
  double vol = 0;
  for (int i = 0; i < N; ++i) vol += 4.18879020478639 * std::pow(a[i] = (i % 2 ? 1.4 : 1.0), 3);
  HostSystem s;
  const double L = std::cbrt(vol / phi);
  s.box.Lx = L;
  s.box.Ly = 0.9 * L;
  s.box.Lz = L / 0.9;
  s.box.shear(strain);
  s.x = Positions("test::x", N);
  s.radius = View1<double>("test::radius", N);
  auto hx = Kokkos::create_mirror_view(s.x);
  auto ha = Kokkos::create_mirror_view(s.radius);
  for (int i = 0; i < N; ++i) {
    ha(i) = a[i];
    for (int tries = 0;; ++tries) {
      const Vec3 r{u(rng) * s.box.Lx, u(rng) * s.box.Ly, u(rng) * s.box.Lz};
      bool ok = true;
      for (int j = 0; j < i && ok; ++j) {
        const Vec3 d = s.box.separation(r, Vec3{hx(j, 0), hx(j, 1), hx(j, 2)});
        ok = norm(d) > a[i] + a[j] + minGap;
      }
      if (ok) {
        hx(i, 0) = r.x, hx(i, 1) = r.y, hx(i, 2) = r.z;
        break;
      }
    }
  }
  Kokkos::deep_copy(s.x, hx);
  Kokkos::deep_copy(s.radius, ha);
  return s;
}

}  // namespace shearjam::test
