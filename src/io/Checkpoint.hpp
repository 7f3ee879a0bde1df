// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Checkpoint.hpp
/// checkpoint.h5: the simulation state, the run's bookkeeping and the resolved input, written
/// atomically (a new file, fsync, rename over the old one), so a crash at any moment leaves the
/// previous good checkpoint or the new one, never a torn file. Each dataset carries a checksum
/// of its values (and the file one of its attributes), so damaged bytes are refused, naming the
/// dataset, rather than read as a state. Every variable is a dataset named in its component's
/// group (format 4; the list is forEachDataset of SimulationState and RunState). Checkpoints of
/// formats 1–3 (packed arrays; format 1 without checksums, read with a warning) still resume.
#include <string>

#include "sim/Configuration.hpp"
#include "sim/RunState.hpp"
#include "sim/SimulationState.hpp"

namespace shearjam {

struct Checkpoint {
  std::string input;  ///< the resolved input (TOML) of the run
  SimulationState sim;
  RunState run;
  int threads = 0;      ///< host threads of the run (bit-identical restarts need the same)
  std::string backend;  ///< Kokkos execution space
};

/// Writes `path` atomically (through `path`.tmp), sealed (sealCheckpoint).
void writeCheckpoint(const std::string& path, const Checkpoint& c);
/// Writes the seal of a checkpoint's current bytes into its first 512 bytes (HDF5's user
/// block): their count and digest, which readCheckpoint checks before HDF5 parses anything, so
/// a damaged or cut file never reaches the HDF5 library (whose 1.10 reader can overflow on
/// corrupt metadata). Tests that edit a checkpoint on purpose reseal it.
void sealCheckpoint(const std::string& path);
/// Reads a checkpoint; throws naming the file (and the dataset) if it is not one or is damaged.
Checkpoint readCheckpoint(const std::string& path);
/// The configuration held by a checkpoint (positions, radii, box, strain).
Configuration configurationOf(const SimulationState& s);

}  // namespace shearjam
