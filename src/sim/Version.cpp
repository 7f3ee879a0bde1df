// SPDX-License-Identifier: BSD-3-Clause
#include "sim/Version.hpp"

#include <fmt/format.h>

#include "KokkosCompat.hpp"
#include "core/Spaces.hpp"

#ifndef SHEARJAM_VERSION
#define SHEARJAM_VERSION "unknown"
#endif

namespace shearjam {

std::string versionNumber() {
  return SHEARJAM_VERSION;
}

std::string backendName() {
  return ExecSpace::name();
}

std::string kokkosVersionString() {
  const int v = kokkosVersionNumber();
  return fmt::format("{}.{}.{}", v / 10000, v / 100 % 100, v % 100);
}

std::string kokkosArgument(const std::string& arg) {
  const std::string ours = kokkosThreadsFlag();
  const std::string other =
      ours == "--kokkos-threads=" ? "--kokkos-num-threads=" : "--kokkos-threads=";
  return arg.rfind(other, 0) == 0 ? ours + arg.substr(other.size()) : arg;
}

std::string versionText() {
  std::string spaces;
  auto add = [&](const char* s) { spaces += spaces.empty() ? s : std::string(", ") + s; };
#ifdef KOKKOS_ENABLE_SERIAL
  add("Serial");
#endif
#ifdef KOKKOS_ENABLE_OPENMP
  add("OpenMP");
#endif
#ifdef KOKKOS_ENABLE_THREADS
  add("Threads");
#endif
#ifdef KOKKOS_ENABLE_CUDA
  add("Cuda");
#endif
#ifdef KOKKOS_ENABLE_HIP
  add("HIP");
#endif
#ifdef KOKKOS_ENABLE_SYCL
  add("SYCL");
#endif
  return fmt::format(
      "shearjam {}\nKokkos {}\nexecution spaces: {} (default: {})\nhost threads: {}\n",
      SHEARJAM_VERSION, kokkosVersionString(), spaces, ExecSpace::name(), hostConcurrency());
}

}  // namespace shearjam
