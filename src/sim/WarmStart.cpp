// SPDX-License-Identifier: BSD-3-Clause
#include "sim/WarmStart.hpp"

#include <algorithm>

#include "sim/HostCopy.hpp"

namespace shearjam {
namespace {
/// x ← x + ratio (x − prev), prev ← the old x. (A free function: nvcc takes no device lambda in
/// a private member.)
void extrapolate(const View2<double>& x, const View2<double>& prev, double ratio) {
  const int ncol = static_cast<int>(x.extent(1));
  Kokkos::parallel_for(
      "Simulation::warmStart", RangePolicy(0, static_cast<int>(x.extent(0))),
      KOKKOS_LAMBDA(const int k) {
        for (int c = 0; c < ncol; ++c) {
          const double last = x(k, c);
          x(k, c) = last + ratio * (last - prev(k, c));
          prev(k, c) = last;
        }
      });
}
}  // namespace

void WarmStart::guess(const View2<double>& x, double at) {
  if (!extrapolate_ || held_ == 0 || at == lastTime_)
    return;  // nothing to extrapolate from, or the same time again
  if (previous_.extent(0) != x.extent(0) || previous_.extent(1) != x.extent(1)) {
    previous_ = View2<double>("Simulation::previousSolution", x.extent(0), x.extent(1));
    held_ = 1;
  }
  const double ratio =
      held_ == 2 ? std::min(2.0, (at - lastTime_) / (lastTime_ - previousTime_)) : 0.0;
  extrapolate(x, previous_, ratio);
  previousTime_ = lastTime_;
  held_ = 2;
}

void WarmStart::solved(double at) {
  lastTime_ = at;
  held_ = std::max(held_, 1);
}

void WarmStart::restart(double at) {
  lastTime_ = at;
  held_ = std::min(held_, 1);
}

WarmStart::History WarmStart::history() const {
  History h;
  h.held = held_;
  h.times = {previousTime_, lastTime_};
  if (held_ == 2) h.previous = toHostVector(previous_);
  return h;
}

void WarmStart::setHistory(const History& h, const View2<double>& x) {
  held_ = h.held, previousTime_ = h.times[0], lastTime_ = h.times[1];
  if (held_ == 2) {
    previous_ = View2<double>("Simulation::previousSolution", x.extent(0), x.extent(1));
    fromHost(h.previous, previous_, "previous solution");
  }
}

}  // namespace shearjam
