// SPDX-License-Identifier: BSD-3-Clause
#include "sim/MemoryGuard.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <Kokkos_Core.hpp>
#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/Spaces.hpp"

#if defined(KOKKOS_ENABLE_CUDA)
#include <cuda_runtime_api.h>
#elif defined(KOKKOS_ENABLE_HIP)
#include <hip/hip_runtime_api.h>
#endif

namespace shearjam {
namespace {

// Measured (perf/NOTES.md, "Memory before the start"), per particle at N = 1000, linear in phi
// (the neighbor lists grow with it), 5% added: the peak of the live Kokkos allocations of a
// packing plus a frictional run was 4741 B at phi = 0.45 and 5457 B at 0.58; the host copy of
// the state (checkpoints, frames) 1375 and 1523 B. The Kokkos, HDF5 and MPI runtimes add
// ~kRuntimeBytes. MemoryGuardTest checks the Views at other phi, and the sum against the
// resident memory measured at N = 108000.
constexpr double kViewBytes = 2400, kViewBytesPerPhi = 5800;
// On top of those (an Euler run's before session 31), measured the same way in session 26: the
// midpoint keeps the step's start (positions, springs, velocities), 486–647 B at phi =
// 0.45–0.58. Since session 31 every scheme, Euler too, keeps a trial state of positions and
// springs beside the live one (sim/State.hpp), so this term applies to all; error
// control adds what a redone step restarts from and rkc its stages, 1504–1727 B (midpoint
// with error control 1360–1583 B). Fits plus 5%, as above.
constexpr double kStepStartBytes = -75, kStepStartBytesPerPhi = 1300;
constexpr double kRedoBytes = 770, kRedoBytesPerPhi = 1800;
// Error control also keeps the redo diagnosis' buffers (sim/RedoDiagnosis: the trial's end
// positions, both geometries and springs, once a step has been redone): measured by
// MemoryGuardTest in session 27 as rkc's peak rising from within the above to 8310 and 8777 B at
// phi = 0.50 and 0.55 (+1340, +1427 B); fit plus 5%.
constexpr double kDiagnosisBytes = 500, kDiagnosisBytesPerPhi = 1820;
constexpr double kHostCopyBytes = 900, kHostCopyBytesPerPhi = 1200;
constexpr double kRuntimeBytes = 40e6;

/// A number from a "key: value kB" line of a /proc-style file (< 0 if absent).
double meminfoBytes(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + ":", 0) != 0) continue;
    std::istringstream s(line.substr(key.size() + 1));
    double kb = -1;
    s >> kb;
    return kb < 0 ? -1 : kb * 1024;
  }
  return -1;
}

/// A single number in a file such as /sys/fs/cgroup/memory.max (< 0 if absent or "max").
double numberIn(const std::string& path) {
  std::ifstream in(path);
  double v = -1;
  if (!(in >> v)) return -1;
  return v;
}

std::string gigabytes(double bytes) {
  return bytes >= 1e9 ? fmt::format("{:.3g} GB", bytes / 1e9)
                      : fmt::format("{:.3g} MB", bytes / 1e6);
}

}  // namespace

MemoryNeed estimateMemory(const Params& p, bool separateDevice) {
  const Params::System& system = p.system;
  const double n = static_cast<double>(system.N);
  double perParticle = kViewBytes + kViewBytesPerPhi * system.phi;
  if (p.integrator.errorControlled())
    perParticle +=
        kRedoBytes + kDiagnosisBytes + (kRedoBytesPerPhi + kDiagnosisBytesPerPhi) * system.phi;
  else
    perParticle += kStepStartBytes + kStepStartBytesPerPhi * system.phi;
  const double views = perParticle * n;
  const double copy = (kHostCopyBytes + kHostCopyBytesPerPhi * system.phi) * n;
  MemoryNeed m;
  if (separateDevice) {
    m.device = views;
    m.host = kRuntimeBytes + copy;
  } else {
    m.host = kRuntimeBytes + views + copy;
  }
  return m;
}

MemoryFree freeMemory(bool separateDevice) {
  MemoryFree f;
  f.host = meminfoBytes("/proc/meminfo", "MemAvailable");
  if (f.host < 0) {
    const long pages = sysconf(_SC_AVPHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    if (pages > 0 && size > 0) f.host = static_cast<double>(pages) * static_cast<double>(size);
  }
  // In a container (cgroup v2) the limit, not the machine, is what the run may use.
  const double limit = numberIn("/sys/fs/cgroup/memory.max");
  const double used = numberIn("/sys/fs/cgroup/memory.current");
  if (limit > 0 && used >= 0) f.host = f.host < 0 ? limit - used : std::min(f.host, limit - used);
  if (separateDevice) {
    size_t freeBytes = 0, total = 0;
#if defined(KOKKOS_ENABLE_CUDA)
    if (cudaMemGetInfo(&freeBytes, &total) == cudaSuccess)
      f.device = static_cast<double>(freeBytes);
#elif defined(KOKKOS_ENABLE_HIP)
    if (hipMemGetInfo(&freeBytes, &total) == hipSuccess) f.device = static_cast<double>(freeBytes);
#endif
    (void)freeBytes, (void)total;
  }
  return f;
}

void requireMemoryFor(const Params& p, const std::string& source, bool ignore) {
  if (ignore) return;
  const bool separate = !Kokkos::SpaceAccessibility<HostSpace, MemSpace>::accessible;
  const MemoryNeed need = estimateMemory(p, separate);
  const MemoryFree free = freeMemory(separate);
  auto refuse = [&](const char* what, double needed, double available) {
    throw InputError(fmt::format(
        "{}: system.N = {} needs about {} of {} memory, more than the {} free; lower system.N, "
        "or pass --ignore-memory to start anyway",
        source, p.system.N, gigabytes(needed), what, gigabytes(available)));
  };
  if (free.host >= 0 && need.host > free.host) refuse("host", need.host, free.host);
  if (free.device >= 0 && need.device > free.device) refuse("device", need.device, free.device);
}

}  // namespace shearjam
