// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Configuration.hpp
/// Initial configurations: generated random bidisperse packings (LF_DEM files: io/LfdemFile.hpp).
#include <string>
#include <vector>

#include "config/Params.hpp"
#include "core/Box.hpp"
#include "core/Vec3.hpp"
#include "neighbors/NeighborList.hpp"
#include "physics/Contacts.hpp"

namespace shearjam {

/// A contact's springs to start from: pair i < j, sliding stretch ξ (from i's side) and rolling
/// stretch ψ, in a (kernels/physics/Contacts.hpp ContactState).
struct ContactSeed {
  int i = 0, j = 0;
  Vec3 xi, psi;
};

struct Configuration {
  Box box;
  Positions x;
  View1<double> radius;
  double strain = 0;  ///< accumulated strain of the file's box (0 for generated packings)
  /// Springs of contacts at the start (LF_DEM's binary configurations carry them); pairs that do
  /// not touch at the start drop theirs, as any separated pair does.
  std::vector<ContactSeed> springs;
};

/// Random non-overlapping bidisperse packing (radii 1 and size_ratio, small_volume_fraction of
/// the solid volume in small particles) in a cubic box at volume fraction phi, seeded.
/// Compresses from φ ≤ 0.3 in stages, relaxing overlaps below tolerance (in a) at each stage.
Configuration generatePacking(const Params::System& system, double tolerance = 1e-4);

/// The same particles renumbered cell by cell, in cells about `width` wide, x (the flow
/// direction) the fastest index, then y, then z; within a cell in their old order. Neighbors
/// then sit close in memory, and stay close under shear, which moves particles along x.
Configuration sortedByCell(const Configuration& c, double width);

/// Particle m of the result is particle order[m] of c.
Configuration permuted(const Configuration& c, const std::vector<int>& order);

/// N particles, their positions and radii allocated, the box unset.
Configuration allocateConfiguration(int N);

/// A neighbor list of the seeds' pairs alone (row i: its seeds' j > i) and their states, active:
/// the "old" history that carryContactHistory maps into a run's first list.
void seededHistory(const std::vector<ContactSeed>& seeds, int N, NeighborList& list,
                   ContactStates& states);

/// Largest overlap (a) of a configuration; negative means the smallest gap.
double largestOverlap(const Configuration& c);

}  // namespace shearjam
