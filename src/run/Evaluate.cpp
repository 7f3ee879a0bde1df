// SPDX-License-Identifier: BSD-3-Clause
#include "run/Evaluate.hpp"

#include "run/Run.hpp"
#include "sim/HostCopy.hpp"
#include "sim/Simulation.hpp"

namespace shearjam {

Evaluation evaluateConfiguration(const Params& params) {
  const Configuration c = initialConfiguration(params.system);
  Simulation sim(params, c);
  const StepInfo info = sim.evaluate();
  Evaluation e;
  e.inputJson = toJson(params);
  e.radius = toHostVector(c.radius);
  auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), c.x);
  for (std::size_t i = 0; i < x.extent(0); ++i)
    for (int k = 0; k < 3; ++k) e.position.push_back(x(i, k));
  e.velocity = rowMajor(sim.velocities());
  for (double& v : e.velocity) v /= sim.rateUnit();
  e.rate = info.rate / sim.rateUnit();
  e.etaR = sim.relativeViscosity(info.stress.total(), info.rate);
  e.stress = info.stress;
  e.cgIterations = info.cgIterations;
  return e;
}

}  // namespace shearjam
