#pragma once
/// \file Tiling.hpp
/// A state tiled k × k × k: the benchmarks' larger systems made from a steady-state checkpoint
/// (every particle keeps its neighborhood, so the gaps, and hence the solver's work per particle,
/// are those of the steady state). The neighbor list is rebuilt at the first step, so contact
/// springs start from zero; velocities and displacements are copied.
#include "SimulationState.hpp"

namespace shearjam {

/// Copy (a, b, c) of particle i is particle i + N (a + k (b + k c)) at
/// r + (a Lx + b·offset, b Ly, c Lz): one Ly up, the Lees–Edwards image is shifted by the offset,
/// so the tiled box has offset k·offset (mod k Lx) and every pair keeps its minimum image.
/// k = 1 returns s itself.
SimulationState tiled(const SimulationState& s, int k);

}  // namespace shearjam
