// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file LfdemFile.hpp
/// Configurations in LF_DEM's text format, read and written.
#include <string>

#include "sim/Configuration.hpp"

namespace shearjam {

/// LF_DEM's text format: a header "# np1 np2 vf lx ly lz vf1 vf2 dispx dispy" (or LF_DEM's newer
/// "... vf2 disp"), a line of those values (with or without a leading "# "), then
/// "x y z radius" per particle. LF_DEM's gradient axis is z, ours y: (x, y, z) → (x, z, y).
/// An LF_DEM binary configuration (io/LfdemBinaryFile.hpp) is read too, with its springs.
Configuration readLfDemConfiguration(const std::string& path);

/// Writes a configuration in LF_DEM's text format, the values line after "# " as LF_DEM's reader
/// wants it (readable by readLfDemConfiguration).
void writeLfDemConfiguration(const std::string& path, const Configuration& c);

}  // namespace shearjam
