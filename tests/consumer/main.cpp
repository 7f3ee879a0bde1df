// SPDX-License-Identifier: BSD-3-Clause
// Built against an installed shearjam (tests/consumer/InstallAndBuild.cmake): a periodic box from
// the kernels, a packing from the core library; exit 0 when both behave.
#include <Kokkos_Core.hpp>
#include <cmath>
#include <cstdio>

#include "core/Box.hpp"
#include "sim/Configuration.hpp"

int main(int argc, char* argv[]) {
  Kokkos::ScopeGuard kokkos(argc, argv);
  shearjam::Params::System system;
  system.N = 40;
  system.phi = 0.2;
  const shearjam::Configuration c = shearjam::generatePacking(system);
  // A point one box length beyond +x and -z wraps back inside.
  const shearjam::Box& box = c.box;
  const shearjam::Vec3 r = box.wrap(shearjam::Vec3{1.25 * box.Lx, 0.5, -0.75 * box.Lz});
  const bool wrapped =
      std::fabs(r.x - 0.25 * box.Lx) < 1e-12 && std::fabs(r.z - 0.25 * box.Lz) < 1e-12;
  const bool packed = c.radius.extent(0) == 40 && shearjam::largestOverlap(c) < 1e-3;
  std::printf("consumer: %d particles, box %.3f, largest overlap %.2e, wrap %s\n",
              static_cast<int>(c.radius.extent(0)), box.Lx, shearjam::largestOverlap(c),
              wrapped ? "ok" : "wrong");
  return wrapped && packed ? 0 : 1;
}
