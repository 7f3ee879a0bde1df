// SPDX-License-Identifier: BSD-3-Clause
#include "sim/RungeKuttaChebyshev.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/ColumnSums.hpp"

namespace shearjam {
namespace {
// Kernels in free functions (nvcc: no extended lambdas in private member functions).

/// out = a·v + b·w + c·x + d·y
void combine(const View2<double>& out, double a, const View2<double>& v, double b,
             const View2<double>& w, double c, const View2<double>& x, double d,
             const View2<double>& y) {
  Kokkos::parallel_for(
      "Simulation::combine", RangePolicy(0, static_cast<int>(out.extent(0))),
      KOKKOS_LAMBDA(const int k) {
        out(k, 0) = a * v(k, 0) + b * w(k, 0) + c * x(k, 0) + d * y(k, 0);
      });
}

double largestMagnitude(const View2<double>& v) {
  double m = 0;
  Kokkos::parallel_reduce(
      "Simulation::maxMagnitude", RangePolicy(0, static_cast<int>(v.extent(0))),
      KOKKOS_LAMBDA(const int k, double& w) { w = math::max(w, math::fabs(v(k, 0))); },
      Kokkos::Max<double>(m));
  return m;
}

/// |v| of a one-column v (sums: one entry).
double euclideanNorm(const View2<double>& v, const HostSums& sums) {
  squaredNorms("Simulation::norm", v, sums);
  return std::sqrt(sums(0));
}

/// ±1 by a fixed hash of the row: a start vector with a share of every mode, the same on
/// every run (restarts stay bit-identical).
void fillProbe(const View2<double>& v) {
  Kokkos::parallel_for(
      "Simulation::probe", RangePolicy(0, static_cast<int>(v.extent(0))),
      KOKKOS_LAMBDA(const int k) {
        const unsigned h = static_cast<unsigned>(k) * 2654435761u;
        v(k, 0) = (h >> 15) & 1u ? 1.0 : -1.0;
      });
}

StressReport interpolate(const StressReport& a, const StressReport& b, double w) {
  StressReport r;
  for (int p = 0; p < kStressParts; ++p)
    r.part[p] = a.part[p] * (1 - w), r.part[p] += b.part[p] * w;
  return r;
}
}  // namespace

RungeKuttaChebyshev::RungeKuttaChebyshev(int stages, int rows) : fixedStages_(stages) {
  const int most = stages == 0 ? kMaxAutoStages : stages;
  stages_.resize(most + 1);
  stabilityBound_.assign(most + 1, 0.0);
  for (int st = stages == 0 ? 2 : stages; st <= most; ++st) {
    stages_[st] = chebyshevStages(st);
    stabilityBound_[st] = chebyshevStabilityBound(st);
  }
  for (auto& v : stageV_) v = View2<double>("Simulation::stageV", rows, 1);
}

void RungeKuttaChebyshev::prepare(StageEvaluator& f, const View2<double>& U0, long step,
                                  int& iterations) {
  if (fixedStages_ == 0 && (spectralRadius_ <= 0 || step % kSpectralInterval == 0))
    estimateSpectralRadius(f, U0, iterations);
}

double RungeKuttaChebyshev::longestStableStep() const {
  // Beyond the most stages' interval the step would be unstable.
  if (fixedStages_ != 0) return Integrator::longestStableStep();
  return stabilityBound_[kMaxAutoStages] / (kStabilityMargin * spectralRadius_);
}

void RungeKuttaChebyshev::estimateSpectralRadius(StageEvaluator& f, const View2<double>& U0,
                                                 int& iterations) {
  View2<double>& v = stageV_[0];
  fillProbe(v);
  double rho = 0;
  for (int it = 0; it < kPowerIterations; ++it) {
    // δv moves no position or spring by more than kProbeDisplacement: the affine motion and
    // the box stay (rate 0), so the difference is the velocities' response to the state alone.
    const double largest = largestMagnitude(v);
    if (!(largest > 0)) break;  // no stiffness at all (F independent of the state)
    const double delta = kProbeDisplacement / largest, length = euclideanNorm(v, probeNorm_);
    iterations += f.evaluate(v, 0.0, delta, 0.0).cgIterations;
    combine(v, 1 / delta, f.velocities(), -1 / delta, U0, 0, U0, 0, U0);  // J v
    rho = euclideanNorm(v, probeNorm_) / length;
    f.resetVelocities();  // each probe's solve starts from U₀
  }
  f.backToStart();
  // A state with no stiffness at all still counts as estimated (0 means none yet).
  spectralRadius_ = rho > 0 ? rho : std::numeric_limits<double>::min();
}

int RungeKuttaChebyshev::stages(double dt) const {
  if (fixedStages_ != 0) return fixedStages_;
  int st = 2;
  while (st < kMaxAutoStages && stabilityBound_[st] < kStabilityMargin * dt * spectralRadius_) ++st;
  return st;
}

SchemeResult RungeKuttaChebyshev::trial(StageEvaluator& f, double dt, const StepInfo& first,
                                        const View2<double>& U0, int& iterations) {
  // Y_j − Y₀ = dt·V_j: every stage is an advance from the step's start, and V_j obeys the
  // stages' recursion with V₀ = 0, V₁ = μ̃₁ U₀; so do the rates.
  SchemeResult r;
  const std::vector<ChebyshevStage>& st = stages_[stages(dt)];
  const int s = static_cast<int>(st.size()) - 1;
  View2<double>& before = stageV_[0];
  View2<double>& last = stageV_[1];
  View2<double>& next = stageV_[2];
  const double rate0 = first.rate;
  Kokkos::deep_copy(before, 0.0);
  combine(last, st[1].muTilde, U0, 0, U0, 0, U0, 0, U0);
  double rateBefore = 0, rateLast = st[1].muTilde * rate0;
  // The step's stress: the stages' interpolated to t + dt/2 (as the midpoint's corrector).
  StepInfo info = first, below = first;
  double cBelow = 0;
  bool bracketed = false;
  for (int j = 2; j <= s; ++j) {
    const StepInfo at = f.evaluate(last, rateLast, dt, st[j - 1].c);  // F(Y_{j−1})
    iterations += at.cgIterations;
    info.maxOverlap = std::max(info.maxOverlap, at.maxOverlap);
    info.cgResidual = std::max(info.cgResidual, at.cgResidual);
    if (!bracketed) {
      const double w = (0.5 - cBelow) / (st[j - 1].c - cBelow);
      info.stress = interpolate(below.stress, at.stress, w);
      info.rateIndependentStress =
          (1 - w) * below.rateIndependentStress + w * at.rateIndependentStress;
      bracketed = st[j - 1].c >= 0.5;
      below = at, cBelow = st[j - 1].c;
    }
    const ChebyshevStage& g = st[j];
    combine(next, g.mu, last, g.nu, before, g.muTilde, f.velocities(), g.gammaTilde, U0);
    const double rateNext =
        g.mu * rateLast + g.nu * rateBefore + g.muTilde * f.rate() + g.gammaTilde * rate0;
    std::swap(before, last), std::swap(last, next);  // (before, last) = (V_{j−1}, V_j)
    rateBefore = rateLast, rateLast = rateNext;
  }
  r.U = &stageV_[1];
  r.rate = rateLast;
  r.info = info;
  return r;
}

}  // namespace shearjam
