// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file MemoryGuard.hpp
/// Before a run allocates anything: the memory it will need, estimated from N, against what the
/// machine has free, so that a run that cannot fit is refused at once instead of swapping for
/// hours. The estimate is linear in N, with per-particle costs measured on this code, linear
/// in phi and larger for the schemes that keep a step's start (perf/NOTES.md, "Memory before
/// the start").
#include <cstdint>
#include <string>

#include "config/Params.hpp"

namespace shearjam {

/// Bytes a run of system.N particles at system.phi with its integrator needs: on the host, and
/// on the device when the execution space's memory is not the host's (0 otherwise: everything
/// counts as host).
struct MemoryNeed {
  double host = 0;
  double device = 0;
};
MemoryNeed estimateMemory(const Params& p, bool separateDevice);

/// Bytes free now (< 0: unknown). Host: MemAvailable of /proc/meminfo, capped by a cgroup's
/// limit; device: the GPU runtime's free memory.
struct MemoryFree {
  double host = -1;
  double device = -1;
};
MemoryFree freeMemory(bool separateDevice);

/// Throws InputError naming `source`, system.N, the estimate and the memory free when the run
/// cannot fit; `ignore` (the CLI's --ignore-memory) skips the check.
void requireMemoryFor(const Params& p, const std::string& source, bool ignore);

}  // namespace shearjam
