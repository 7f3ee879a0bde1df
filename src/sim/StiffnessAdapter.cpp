// SPDX-License-Identifier: BSD-3-Clause
#include "sim/StiffnessAdapter.hpp"

#include <algorithm>
#include <cmath>

namespace shearjam {

StiffnessAdapter::StiffnessAdapter(const Params& p, double floor, double strain)
    : adaptive_(p.physics.knAuto()),
      softensAlways_(p.physics.kn_softening == choice::KnSoftening::Always),
      target_(p.physics.overlap_target),
      interval_(0.1 * p.run.output_strain),
      transientEnd_(p.run.transient_strain),
      floor_(floor) {
  window_.start = strain;
}

double StiffnessAdapter::next(double kn, double overlap, double strain) {
  if (!adaptive_) return kn;
  window_.overlap = std::max(window_.overlap, overlap);
  if (std::fabs(strain - window_.start) < interval_) return kn;
  const double ratio = window_.overlap / target_;
  double next = kn;
  if (ratio > 1)
    next = kn * std::min(ratio, 2.0);
  else if (ratio > 0 && ratio < 0.5 && (softensAlways_ || strain < transientEnd_))
    next = std::max(kn * 0.9, floor_);
  window_ = Window{strain, -1e300};
  return next;
}

}  // namespace shearjam
