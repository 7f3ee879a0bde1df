// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file CheckpointLegacy.hpp
/// The reader of checkpoint formats 1 to 3 (packed arrays), so that old runs still resume.
#include "io/CheckedGroup.hpp"
#include "io/Checkpoint.hpp"

namespace shearjam {

/// Fills c.sim and c.run from the root group of a format 1–3 checkpoint; throws on a malformed
/// or missing dataset.
void readLegacyCheckpoint(const CheckedGroup& root, Checkpoint& c);

}  // namespace shearjam
