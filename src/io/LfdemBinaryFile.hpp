// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file LfdemBinaryFile.hpp
/// LF_DEM's binary configurations (its checkpoints' conf_ files, format 2): the particles, the
/// box and the springs of every active contact.
#include <string>

#include "sim/Configuration.hpp"

namespace shearjam {

/// Whether `path` starts as an LF_DEM binary configuration (int32 −1, then its format).
bool isLfDemBinaryConfiguration(const std::string& path);

/// Reads the format-2 layout (little-endian): int32 −1, int32 2, int32 np; float64 vf, lx, ly, lz,
/// Lees–Edwards shift x, y; np × float64 (x, y, z, radius); uint32 contacts; per contact uint32
/// p0 < p1 and float64 disp_tan[3], disp_rolling[3]. LF_DEM's gradient axis is z, ours y:
/// (x, y, z) → (x, z, y) for positions and the sliding stretch ξ = P disp_tan; the rolling
/// stretch is ψ = −P disp_rolling (LF_DEM's rolling velocity is 2 a_red (ω1 − ω0) × n, ours
/// a_ij (Ω_i − Ω_j) × n, and the swap turns the angular velocities' sign). Throws InputError
/// naming the file and what does not fit.
Configuration readLfDemBinaryConfiguration(const std::string& path);

}  // namespace shearjam
