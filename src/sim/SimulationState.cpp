// SPDX-License-Identifier: BSD-3-Clause
// Simulation's state between steps as a host copy (checkpoints), and back.
#include <string>
#include <vector>

#include "sim/HostCopy.hpp"
#include "sim/Simulation.hpp"

namespace shearjam {
namespace {
/// Blocks as (n, row, column) host values, whatever the View's layout.
std::vector<double> blocksToHost(const BlockMatrices& m) {
  const auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), m);
  std::vector<double> out(36 * h.extent(0));
  for (size_t n = 0; n < h.extent(0); ++n)
    for (int q = 0; q < 6; ++q)
      for (int u = 0; u < 6; ++u) out[36 * n + 6 * q + u] = h(n, q, u);
  return out;
}
BlockMatrices blocksFromHost(const std::vector<double>& v, const char* label) {
  BlockMatrices m(std::string(label), v.size() / 36);
  auto h = Kokkos::create_mirror_view(m);
  for (size_t n = 0; n < h.extent(0); ++n)
    for (int q = 0; q < 6; ++q)
      for (int u = 0; u < 6; ++u) h(n, q, u) = v[36 * n + 6 * q + u];
  Kokkos::deep_copy(m, h);
  return m;
}
}  // namespace

SimulationState Simulation::state() const {
  SimulationState s;
  s.box = live_.box;
  const auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), live_.x);
  const int N = static_cast<int>(x.extent(0));
  s.x.resize(3 * static_cast<size_t>(N));
  for (int i = 0; i < N; ++i)
    for (int d = 0; d < 3; ++d) s.x[3 * i + d] = x(i, d);
  s.radius = toHostVector(radius_);
  s.strain = strain_, s.time = time_, s.rate = rate_, s.steps = steps_;
  s.evaluations = evaluations_;
  s.nextStep = control_.nextStep(), s.rejectedSteps = rejectedSteps_;
  s.redoCauses.assign(redoCounts_.n.begin(), redoCounts_.n.end());
  s.spectralRadius = integrator_->spectralRadius();
  s.lastStepSlip = lastStepSlip_;
  s.rateChange = imposedStress_.rateChange();
  s.kn = forceModel_.contact.kn;
  s.strainAtAdaptation = stiffness_.window().start;
  s.overlapInWindow = stiffness_.window().overlap;
  s.driftSinceBuild = driftSinceBuild_, s.strainSinceBuild = strainSinceBuild_;
  s.needBuild = needBuild_ ? 1 : 0;
  if (!needBuild_) {
    s.offsets = toHostVector(op_.list.offsets);
    s.neighbors = toHostVector(op_.list.neighbors);
    s.neighbors.resize(static_cast<size_t>(op_.list.pairs));
    const auto c = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), live_.contacts.state);
    for (int k = 0; k < op_.list.pairs; ++k) {
      const ContactState& e = c(k);
      s.xi.insert(s.xi.end(), {e.xi.x, e.xi.y, e.xi.z});
      s.psi.insert(s.psi.end(), {e.psi.x, e.psi.y, e.psi.z});
      s.flags.push_back(e.flags);
    }
  }
  s.W = toHostVector(W_);
  if (imposedStress_.active()) s.parts = toHostVector(imposedStress_.columns());
  s.displacement = toHostVector(displacement_);
  const WarmStart::History history = warmStart_.history();
  s.solveHistory = history.held, s.solveTimes = history.times;
  s.previousSolution = history.previous;
  if (precond_.keptInverse().extent(0) > 0 && !needBuild_) {
    s.pivotInverse = blocksToHost(precond_.keptInverse());
    s.pivots = blocksToHost(precond_.keptPivots());
    s.pivotLayout = precond_.keptLayout();
  }
  return s;
}

void Simulation::restore(const SimulationState& s) {
  const int N = static_cast<int>(radius_.extent(0));
  if (s.particles() != N || s.x.size() != 3 * s.radius.size())
    throw std::runtime_error(
        fmt::format("state: {} particles, but this simulation has {}", s.particles(), N));
  live_.box = s.box;
  auto x = Kokkos::create_mirror_view(live_.x);
  for (int i = 0; i < N; ++i)
    for (int d = 0; d < 3; ++d) x(i, d) = s.x[3 * i + d];
  Kokkos::deep_copy(live_.x, x);
  fromHost(s.radius, radius_, "radius");
  strain_ = s.strain, time_ = s.time, rate_ = s.rate, steps_ = s.steps;
  evaluations_ = s.evaluations;
  control_.setNextStep(s.nextStep), rejectedSteps_ = s.rejectedSteps;
  lastStepSlip_ = s.lastStepSlip;
  redoCounts_ = RedoCounts{};
  // An older state's redos have no cause: the causes then sum to fewer than rejectedSteps_.
  if (s.redoCauses.size() == redoCounts_.n.size())
    std::copy(s.redoCauses.begin(), s.redoCauses.end(), redoCounts_.n.begin());
  imposedStress_.setRateChange(s.rateChange);
  setStiffness(s.kn);
  integrator_->setSpectralRadius(s.spectralRadius);  // after setStiffness, which rescales it
  stiffness_.setWindow({s.strainAtAdaptation, s.overlapInWindow});
  driftSinceBuild_ = s.driftSinceBuild, strainSinceBuild_ = s.strainSinceBuild;
  needBuild_ = s.needBuild != 0;
  if (!needBuild_) {
    const int pairs = static_cast<int>(s.neighbors.size());
    if (s.offsets.size() != static_cast<size_t>(N) + 1 || s.flags.size() != s.neighbors.size() ||
        s.xi.size() != 3 * s.neighbors.size() || s.psi.size() != s.xi.size())
      throw std::runtime_error("state: the neighbor list and contact arrays do not match");
    NeighborList list;
    list.offsets = View1<int>("NeighborList::offsets", N + 1);
    list.neighbors = View1<int>("NeighborList::neighbors", pairs);
    list.pairs = pairs;
    fromHost(s.offsets, list.offsets, "neighbor offsets");
    fromHost(s.neighbors, list.neighbors, "neighbors");
    trial_.contacts = ContactHistory{};  // made again below, after the copy is released
    ContactStates states("Contacts::state", pairs);
    auto h = Kokkos::create_mirror_view(states);
    for (int k = 0; k < pairs; ++k) {
      h(k).xi = Vec3{s.xi[3 * k], s.xi[3 * k + 1], s.xi[3 * k + 2]};
      h(k).psi = Vec3{s.psi[3 * k], s.psi[3 * k + 1], s.psi[3 * k + 2]};
      h(k).flags = s.flags[k];
    }
    Kokkos::deep_copy(states, h);
    op_.list = list;
    carryContactHistory(list, states, list, live_.contacts);  // same list: copies, finds mirrors
    states = ContactStates();
    resetTrialSprings();
  }
  fromHost(s.W, W_, "velocities");
  fromHost(s.displacement, displacement_, "non-affine displacement");
  if (imposedStress_.active())
    fromHost(s.parts, imposedStress_.columns(), "stress-control velocities");
  warmStart_.setHistory({s.solveHistory, s.solveTimes, s.previousSolution},
                        imposedStress_.active() ? imposedStress_.columns() : W_);
  const size_t blocks = 36 * static_cast<size_t>(N);
  if (!needBuild_ && s.pivotInverse.size() == blocks &&
      (s.pivots.empty() || s.pivots.size() == blocks))
    precond_.keepFactorization(blocksFromHost(s.pivotInverse, "SGS::inverse"),
                               blocksFromHost(s.pivots, "SGS::pivot"), s.pivotLayout, op_.list);
}

}  // namespace shearjam
