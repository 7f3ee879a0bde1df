// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file EisenstatLoops.hpp
/// The loop executors eisenstatIterations (solver/EisenstatCg.hpp) is written over: each runs
/// forEach (rows), sum (rows that add per-column sums) and sweep (a Gauss–Seidel sweep) its own
/// way: kernels launched over every column at once, the loops in order in the calling thread,
/// or one team of host threads over pipelined domains.
#include "solver/ConjugateGradient.hpp"
#include "solver/SymmetricGaussSeidel.hpp"

namespace shearjam {
namespace detail {

/// Kernels launched on ExecSpace, every row in parallel (sweeps class by class).
struct LaunchedLoops {
  HostSums sums;  ///< at least the largest `count` of sum()

  template <class F>
  void forEach(const char* label, int n, const F& f) const {
    Kokkos::parallel_for(label, RangePolicy(0, n), f);
  }
  template <class Row>
  void sum(const char* label, int n, const Row& row, double* out, int count) const {
    const HostSums s(Kokkos::subview(sums, std::make_pair(0, count)));
    reduceColumns(label, n, row, s);
    for (int k = 0; k < count; ++k) out[k] = s(k);
  }
  template <class F>
  void sweep(const SymmetricGaussSeidel& S, bool ascending, const char* label, const F& f) const {
    S.forEachClass(ascending, label, f);
  }
};

/// The same loops run in order in the calling thread (host memory only): one solve per
/// thread. Sweeps go in rank order, so a sweep is the same sweep.
struct InlineLoops {
  template <class F>
  void forEach(const char*, int n, const F& f) const {
    for (int i = 0; i < n; ++i) f(i);
  }
  template <class Row>
  void sum(const char*, int n, const Row& row, double* out, int count) const {
    for (int k = 0; k < count; ++k) out[k] = 0;
    for (int i = 0; i < n; ++i) row(i, out);
  }
  template <class F>
  void sweep(const SymmetricGaussSeidel& S, bool ascending, const char* label, const F& f) const {
    if (S.order.pipelined) return S.pipeline.sweep(ascending, label, f);  // one thread: by rank
    const int N = static_cast<int>(S.order.items.extent(0));
    if (ascending)
      for (int n = 0; n < N; ++n) f(n);
    else
      for (int n = N - 1; n >= 0; --n) f(n);
  }
};

/// The loops run by one team of host threads, thread d on pipelined domain d (host memory
/// only). Every loop runs over N rows by position, or 6N entries by position or particle, and
/// thread d takes domain d's share, the rows its sweeps write: sweeps and sums need no barrier
/// before them. A sum adds each thread's partial sum, in thread order, in every thread (the
/// same values everywhere, so every thread takes the same branches); it is the one barrier of
/// a sum, its partials alternating between two buffers so that the next sum cannot overwrite
/// them early. forEach ends with a barrier (its rows may be read by any thread next).
struct TeamLoops {
  const SweepPipeline::Member& member;
  const SweepPipeline& pipeline;
  int N;             ///< rows (particles)
  double* partials;  ///< 2 × threads × kMaxColumns, shared by the team
  mutable long long sweeps = 0;
  mutable int sums = 0;

  std::pair<int, int> share(int n) const {
    const int d = member.team_rank(), per = n / N;
    return {pipeline.first(d) * per, pipeline.first(d + 1) * per};
  }
  template <class F>
  void forEach(const char*, int n, const F& f) const {
    const auto [begin, end] = share(n);
    for (int i = begin; i < end; ++i) f(i);
    member.team_barrier();
  }
  template <class Row>
  void sum(const char*, int n, const Row& row, double* out, int count) const {
    const int T = member.team_size();
    double* buffer = partials + (sums++ % 2) * T * kMaxColumns;
    double mine[kMaxColumns] = {};  // local: no store per row to the shared buffer
    const auto [begin, end] = share(n);
    for (int i = begin; i < end; ++i) row(i, mine);
    for (int k = 0; k < count; ++k) buffer[member.team_rank() * kMaxColumns + k] = mine[k];
    member.team_barrier();
    for (int k = 0; k < count; ++k) {
      out[k] = 0;
      for (int t = 0; t < T; ++t) out[k] += buffer[t * kMaxColumns + k];
    }
  }
  template <class F>
  void sweep(const SymmetricGaussSeidel&, bool ascending, const char*, const F& f) const {
    pipeline.sweepDomain(member.team_rank(), ++sweeps, ascending, f);
  }
};

}  // namespace detail
}  // namespace shearjam
