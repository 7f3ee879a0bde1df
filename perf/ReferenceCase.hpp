// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file ReferenceCase.hpp
/// The issue-8 reference case: N bidisperse spheres (1 : 1.4) at phi = 0.50, stress control
/// sigma/sigma0 = 10, {mu_s, mu_r} = {1, 0} (or mu_r given), lambda = 0.05, delta = 1e-3,
/// xi_max = 0.5, k_n = 1e4 F0/a, k_t = k_r = 0.5 k_n, disp_max = 1e-3, midpoint (as LF_DEM ran it).
#include <string>

#include "config/Params.hpp"

namespace shearjam {

inline Params referenceParams(int N, double muR = 0,
                              choice::Method method = choice::Method::Midpoint) {
  Params p;
  p.system.N = N;
  p.system.phi = 0.50;
  p.shear.control = choice::Control::Stress;
  p.shear.stress = 10;
  p.physics.mu_s = 1;
  p.physics.mu_r = muR;
  p.physics.debye_length = 0.05;
  p.physics.lub_regularization = 1e-3;
  p.physics.lub_cutoff = 0.5;
  p.physics.kn = 1e4;
  p.physics.kt_ratio = 0.5;
  p.physics.kr_ratio = 0.5;
  p.integrator.disp_max = 1e-3;
  p.integrator.method = method;
  return p;
}

}  // namespace shearjam
