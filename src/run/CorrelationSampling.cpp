// SPDX-License-Identifier: BSD-3-Clause
#include "run/CorrelationSampling.hpp"

#include <algorithm>

#include "observables/VelocityCorrelation.hpp"
#include "sim/RunState.hpp"
#include "sim/Simulation.hpp"

namespace shearjam {

View2<double> meanNonaffineVelocity(const Simulation& sim, double interval) {
  const View2<double>& D = sim.nonaffineDisplacement();
  View2<double> v("Run::meanNonaffineVelocity", D.extent(0), 3);
  const double scale = 1 / (interval * sim.rateUnit());
  Kokkos::parallel_for(
      "Run::meanNonaffineVelocity", RangePolicy(0, static_cast<int>(D.extent(0))),
      KOKKOS_LAMBDA(const int i) {
        for (int q = 0; q < 3; ++q) v(i, q) = D(i, q) * scale;
      });
  return v;
}

std::size_t correlationBins(const Box& b) {
  return static_cast<std::size_t>(0.5 * std::min({b.Lx, b.Ly, b.Lz}) / kCorrelationBin);
}

void addCorrelationSample(const Simulation& sim, const View2<double>& v, RunState& st,
                          bool perRow) {
  const std::size_t bins = correlationBins(sim.box());
  View1<double> sums("Run::correlationSums", bins), counts("Run::correlationCounts", bins);
  addVelocityCorrelation(sim.box(), sim.configuration().x, v, kCorrelationBin, sums, counts);
  auto hs = Kokkos::create_mirror_view_and_copy(HostSpace(), sums);
  auto hc = Kokkos::create_mirror_view_and_copy(HostSpace(), counts);
  const std::size_t at = perRow ? st.correlationSums.size() : 0;
  st.correlationSums.resize(at + bins, 0.0), st.correlationCounts.resize(at + bins, 0.0);
  for (std::size_t k = 0; k < bins; ++k)
    st.correlationSums[at + k] += hs(k), st.correlationCounts[at + k] += hc(k);
}

}  // namespace shearjam
