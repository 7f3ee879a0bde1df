#pragma once
// What the host threads can give at once, to read a measured speed-up against: the same loops
// timed on thread 0 alone, then on every thread at once, one bound by the FMA units and one by
// the cache's latency. Virtual cores need not run at one speed: on this VM either core ran the
// FMA loop up to 1.5× slower than the other for minutes, and the 1-thread N = 500 case up to 28%
// slower (perf/NOTES.md, eighth session).
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <numeric>
#include <random>
#include <vector>

namespace shearjam {

struct ParallelCeiling {
  double balanced = 1;  ///< T · t_alone / max_i t_i: the best speed-up of work split in equal parts
  double dynamic = 1;   ///< Σ_i t_alone / t_i: the best speed-up of work the threads share out
};

namespace detail {

/// The loops' start and their results: globals the clock calls might touch, so the compiler can
/// neither fold the loops nor move them out of the timing.
inline std::atomic<double> ceilingSeed{1.0};
inline std::atomic<int> ceilingSink{0};

/// Seconds for 64 independent chains of 4·10⁷ FMAs each (vectorized: 8 chains per register,
/// enough to keep the FMA units busy), about 50 ms.
inline double fmaSeconds() {
  const auto t0 = std::chrono::steady_clock::now();
  const double start = ceilingSeed.load(std::memory_order_relaxed);
  double a[64];
  for (int k = 0; k < 64; ++k) a[k] = start + 1e-9 * k;
  for (int n = 0; n < 40000000; ++n)
    for (int k = 0; k < 64; ++k) a[k] = a[k] * 0.999999999 + 1e-9;
  double sum = 0;
  for (double v : a) sum += v;
  ceilingSink.store(sum > 0, std::memory_order_relaxed);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// A random cycle through 512 kB, which a core's L2 holds and its prefetchers cannot follow: the
/// loads of a sweep's partners at N <= 2000.
inline std::vector<int> chaseCycle() {
  std::vector<int> order(1 << 17), next(order.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(1));
  for (size_t k = 0; k < order.size(); ++k) next[order[k]] = order[(k + 1) % order.size()];
  return next;
}

/// Seconds for 10^7 dependent loads along the cycle (about 50 ms).
inline double chaseSeconds(const std::vector<int>& next) {
  const auto t0 = std::chrono::steady_clock::now();
  int k = 0;
  for (int n = 0; n < 10000000; ++n) k = next[k];
  ceilingSink.store(k, std::memory_order_relaxed);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace detail

/// The lower over both loops of the median over `repeats` rounds, each timing thread 0 alone (the
/// others idle) and then every host thread at once, each chasing a cycle of its own.
inline ParallelCeiling measureParallelCeiling(int repeats = 3) {
  using Host = Kokkos::DefaultHostExecutionSpace;
  const int T = Host().concurrency();
  std::vector<std::vector<int>> cycles(T);
  std::vector<double> seconds(T);
  const auto time = [&](bool chase, bool all) {  // one code for both, so that it compiles the same
    Kokkos::parallel_for(
        "ParallelCeiling", Kokkos::RangePolicy<Host>(0, T, Kokkos::ChunkSize(1)), [&](const int i) {
          if (cycles[i].empty()) cycles[i] = detail::chaseCycle();  // first touch
          if (all || i == 0)
            seconds[i] = chase ? detail::chaseSeconds(cycles[i]) : detail::fmaSeconds();
        });
  };
  const auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  ParallelCeiling lower{1e300, 1e300};
  for (const bool chase : {false, true}) {
    std::vector<double> balanced, dynamic;
    for (int r = 0; r < repeats; ++r) {
      time(chase, false);
      const double alone = seconds[0];
      time(chase, true);
      double slowest = 0, shared = 0;
      for (double s : seconds) slowest = std::max(slowest, s), shared += alone / s;
      balanced.push_back(T * alone / slowest);
      dynamic.push_back(shared);
    }
    lower.balanced = std::min(lower.balanced, median(balanced));
    lower.dynamic = std::min(lower.dynamic, median(dynamic));
  }
  return lower;
}

}  // namespace shearjam
