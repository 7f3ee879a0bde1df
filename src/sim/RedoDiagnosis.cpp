// SPDX-License-Identifier: BSD-3-Clause
#include "sim/RedoDiagnosis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "sim/StepKernels.hpp"

namespace shearjam {

const char* redoCauseName(RedoCause c) {
  static const char* const names[kRedoCauses] = {"onset", "release", "cone", "other", "unusable"};
  return names[static_cast<int>(c)];
}

std::string RedoDiagnosis::initialPath() {
  const char* p = std::getenv("SHEARJAM_REDO_LOG");
  return p ? p : "";
}

namespace {
template <class V>
auto host(const V& v) {
  return Kokkos::create_mirror_view_and_copy(HostSpace(), v);
}

constexpr int kConeBits = ContactState::kSliding | ContactState::kRollingCapped;
}  // namespace

RedoRecord RedoDiagnosis::diagnose(const StepTrial& t, bool locate) {
  const NeighborList& list = *t.list;
  const int N = static_cast<int>(t.radius.extent(0));
  // The trial's end as the step would have made it: positions, geometry, and springs advanced
  // from the start and constrained there (what the next step's start would constrain).
  if (static_cast<int>(xEnd_.extent(0)) != N) xEnd_ = Positions("RedoDiagnosis::x", N);
  Box after = t.start;
  after.shear(t.rate * t.dt);
  advancePositions(after, t.x0, t.U, t.rate, t.dt, xEnd_);
  computePairGeometry(t.start, t.x0, t.radius, list, gStart_);
  computePairGeometry(after, xEnd_, t.radius, list, gEnd_);
  if (sEnd_.extent(0) != t.from.extent(0))
    sEnd_ = ContactStates("RedoDiagnosis::state", t.from.extent(0));
  advanceContacts(list, t.lastGeom, t.radius, t.U, t.rate, t.dt, t.from, sEnd_);
  constrainContacts(*t.law, list, gEnd_, t.radius, ContactHistory{sEnd_, t.history->mirror});

  const auto offsets = host(list.offsets), nbr = host(list.neighbors);
  const auto mirror = host(t.history->mirror);
  const auto g0 = host(gStart_), g1 = host(gEnd_);
  const auto s0 = host(t.from), s1 = host(sEnd_);
  auto stateOf = [&](int i, int k) { return nbr(k) > i ? k : mirror(k); };
  auto onset = [&](int k) { return g0(k).h >= 0 && g1(k).h < 0; };
  auto release = [&](int k) { return g0(k).h < 0 && g1(k).h >= 0; };
  auto cone = [&](int i, int k) {
    const int f0 = s0(stateOf(i, k)).flags, f1 = s1(stateOf(i, k)).flags;
    return (f0 & f1 & ContactState::kActive) && ((f0 ^ f1) & kConeBits);
  };

  RedoRecord r;
  r.dt = t.dt, r.error = t.error;
  for (int i = 0; i < N; ++i)
    for (int k = offsets(i); k < offsets(i + 1); ++k) {
      if (nbr(k) < i) continue;
      if (onset(k)) {
        ++r.onsets, r.closestApproach = std::min(r.closestApproach, g1(k).h);
        r.onsetPairs.emplace_back(i, nbr(k));
      }
      r.releases += release(k) ? 1 : 0;
      r.cones += cone(i, k) ? 1 : 0;
    }
  std::sort(r.onsetPairs.begin(), r.onsetPairs.end());
  if (!locate) {  // an accepted step (log on): its onsets date the next redos' contacts
    recentOnsets_.insert(recentOnsets_.begin(), r.onsetPairs);
    if (static_cast<int>(recentOnsets_.size()) > kAges) recentOnsets_.pop_back();
    return r;
  }

  // The estimate's largest term (Simulation::localError): positions, the affine motion of the
  // rate change across the widest pair, and the slips of the last evaluation's acting springs.
  const auto dU = host(t.dU);
  const auto radius = host(t.radius);
  const auto gl = host(t.lastGeom);
  const auto sl = host(t.history->state);
  const double dRate = t.rate - t.rate0;
  auto consider = [&](double v, char where, int i, int j, double bound = 1e300) {
    const double term = t.coneBounded ? std::min(v, bound) : v;
    if (term > r.located) r.located = term, r.where = where, r.i = i, r.j = j;
    r.coneBounded = std::max(r.coneBounded, std::min(v, bound));
  };
  for (int i = 0; i < N; ++i)
    consider(t.dt * norm(Vec3{dU(6 * i, 0), dU(6 * i + 1, 0), dU(6 * i + 2, 0)}), 'x', i, -1);
  consider(t.dt * std::fabs(dRate) * 2 * t.largestRadius, 'g', -1, -1);
  const ContactLaw& c = *t.law;
  if (c.frictional())
    for (int i = 0; i < N; ++i)
      for (int k = offsets(i); k < offsets(i + 1); ++k) {
        const int j = nbr(k);
        if (j < i || !(sl(k).flags & ContactState::kActive)) continue;
        auto w = [&](int p, int q) {
          return Vec3{dU(p + q, 0), dU(p + q + 1, 0), dU(p + q + 2, 0)};
        };
        Vec3 ut, ur;
        contactVelocities(gl(k), radius(i), radius(j), w(6 * i, 0), w(6 * j, 0), w(6 * i, 3),
                          w(6 * j, 3), dRate, ut, ur);
        // A stretch can be off by no more than its cone's diameter.
        double sCone, rCone;
        c.coneRadii(gl(k), radius(i), radius(j), sCone, rCone);
        consider(c.muS > 0 ? t.dt * norm(ut) : 0, 's', i, j, 2 * sCone);
        consider(c.muR > 0 ? t.dt * norm(ur) : 0, 'r', i, j, 2 * rCone);
      }

  // The pairs at that place: the pair itself, the worst particle's pairs, or (a rate change,
  // which moves everything) every pair. The first cause found names the pair: the deepest
  // onset, the widest release, a cone change, else the closest pair for the record.
  int bestRank = kRedoCauses;
  double bestKey = 0;
  auto name = [&](int i, int k) {
    const int rank = onset(k) ? 0 : release(k) ? 1 : cone(i, k) ? 2 : 3;
    const double key = rank == 1 ? -g1(k).h : g1(k).h;  // smaller is better
    if (rank < bestRank || (rank == bestRank && key < bestKey)) {
      bestRank = rank, bestKey = key;
      r.pi = i, r.pj = nbr(k), r.h0 = g0(k).h, r.h1 = g1(k).h;
      r.flags0 = s0(stateOf(i, k)).flags, r.flags1 = s1(stateOf(i, k)).flags;
    }
  };
  auto pairsOf = [&](int i) {
    for (int k = offsets(i); k < offsets(i + 1); ++k) name(i, k);
  };
  if (r.where == 'x') {
    pairsOf(r.i);
  } else if (r.where == 's' || r.where == 'r') {
    for (int k = offsets(r.i); k < offsets(r.i + 1); ++k)
      if (nbr(k) == r.j) name(r.i, k);
  } else {
    for (int i = 0; i < N; ++i) pairsOf(i);
  }
  r.cause = bestRank < 3 ? static_cast<RedoCause>(bestRank) : RedoCause::Other;
  const std::pair<int, int> named{std::min(r.pi, r.pj), std::max(r.pi, r.pj)};
  for (size_t a = 0; a < recentOnsets_.size() && r.pi >= 0; ++a)
    if (std::binary_search(recentOnsets_[a].begin(), recentOnsets_[a].end(), named)) {
      r.age = static_cast<int>(a) + 1;
      break;
    }
  return r;
}

void RedoDiagnosis::log(long step, double strain, int stages, double tol, bool accepted,
                        const RedoRecord& r) {
  if (path_.empty()) return;
  if (!out_.is_open()) {
    out_.open(path_, std::ios::app);
    out_ << "step,strain,stages,dt,error,tol,accepted,cause,where,i,j,located,pair_i,pair_j,h0,h1,"
            "flags0,flags1,onsets,releases,cones,deepest_onset_h,contact_age,cone_bounded\n";
  }
  out_ << fmt::format(
      "{},{:.8g},{},{:.6g},{:.6g},{:g},{},{},{},{},{},{:.6g},{},{},{:.6g},{:.6g},"
      "{},{},{},{},{},{:.6g},{},{:.6g}\n",
      step, strain, stages, r.dt, r.error, tol, accepted ? 1 : 0,
      accepted ? "accepted" : redoCauseName(r.cause), r.where, r.i, r.j, r.located, r.pi, r.pj,
      r.h0, r.h1, r.flags0, r.flags1, r.onsets, r.releases, r.cones, r.closestApproach, r.age,
      r.coneBounded);
  out_.flush();
}

}  // namespace shearjam
