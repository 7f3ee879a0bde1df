// SPDX-License-Identifier: BSD-3-Clause
// The LF_DEM configuration reader: InputError, or a configuration of finite positive box lengths
// with every particle inside the box and a finite positive radius.
#include <Kokkos_Core.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "FuzzInput.hpp"
#include "io/LfdemFile.hpp"

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  Kokkos::initialize(*argc, *argv);
  std::atexit(Kokkos::finalize);
  return 0;
}

namespace {
bool inRange(double v, double L) {
  return std::isfinite(v) && v >= 0 && v < L;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = shearjam::fuzz::writeInput("configuration.dat", data, size);
  try {
    const shearjam::Configuration c = shearjam::readLfDemConfiguration(path);
    const shearjam::Box& b = c.box;
    for (double L : {b.Lx, b.Ly, b.Lz})
      if (!(std::isfinite(L) && L > 0)) std::abort();
    if (!inRange(b.offset, b.Lx) || !std::isfinite(c.strain)) std::abort();
    auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), c.x);
    auto a = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), c.radius);
    if (x.extent(0) != a.extent(0)) std::abort();
    for (std::size_t i = 0; i < a.extent(0); ++i)
      if (!inRange(x(i, 0), b.Lx) || !inRange(x(i, 1), b.Ly) || !inRange(x(i, 2), b.Lz) ||
          !(std::isfinite(a(i)) && a(i) > 0))
        std::abort();
  } catch (const shearjam::InputError&) {
  }
  return 0;
}
