// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Units.hpp
/// Internal units (docs/model.md): lengths a, 6πη0 = 1, so the solvent viscosity η0 is 1/(6π).
namespace shearjam {

constexpr double kSixPi = 18.849555921538759;  ///< 6π = 1/η0 in internal units

}  // namespace shearjam
