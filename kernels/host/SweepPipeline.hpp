// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file SweepPipeline.hpp
/// Host threads sweeping the domains of a pipelined SweepOrder at once, thread d over domain d
/// in its order. A row whose earlier partners (forward sweep: lower rank; backward: higher)
/// include rows of other domains first waits until those domains' progress counters have
/// passed them. Each row then reads exactly what it reads in the sequential sweep in rank
/// order, so the result is that sweep's, bit for bit, for any timing of the threads.
/// The ranks interleave the domains by their progress, so a row waits only for rows the other
/// threads reach at the same pace before it: at equal speeds nobody waits.
/// Host memory spaces only (the counters are std::atomic); with fewer threads than domains the
/// sweep runs in rank order in the calling thread.
///
/// Forward progress. A thread spins on another's counter, which Kokkos does not promise to end
/// in general; here it ends because (1) a sweep runs only where a team of domains() host threads
/// fits (concurrent()), and its team_barrier, before any wait, returns only once every member
/// runs: the members are then OS threads, which the OS schedules (the spin yields after 1000
/// tries, for an oversubscribed host); (2) a row waits only for rows earlier in one strict total
/// order (the ranks; backward: the reverse), so the earliest row not yet swept waits for none,
/// and some thread always advances. tests/PreconditionerTest.cpp stalls each thread in turn.
#include <algorithm>
#include <atomic>
#include <memory>
#include <thread>

#include "neighbors/SweepOrder.hpp"

namespace shearjam {

class SweepPipeline {
 public:
  using HostTeam = Kokkos::TeamPolicy<Kokkos::DefaultHostExecutionSpace>;
  using Member = HostTeam::member_type;
  static_assert(
      Kokkos::SpaceAccessibility<Kokkos::DefaultHostExecutionSpace, HostSpace>::accessible,
      "the progress counters and the waits live in HostSpace: host threads only");

  SweepPipeline() = default;

  /// The waits of `order` (pipelined) over every entry of `list`, which it was built from.
  SweepPipeline(const SweepOrder& order, const NeighborList& list) : start_(order.start) {
    const int D = order.count(), N = static_cast<int>(order.items.extent(0));
    const auto offsets = Kokkos::create_mirror_view_and_copy(HostSpace(), list.offsets);
    const auto nbr = Kokkos::create_mirror_view_and_copy(HostSpace(), list.neighbors);
    const auto items = Kokkos::create_mirror_view_and_copy(HostSpace(), order.items);
    const auto position = Kokkos::create_mirror_view_and_copy(HostSpace(), order.position);
    const auto rank = Kokkos::create_mirror_view_and_copy(HostSpace(), order.rank);
    HostInts domainOf("SweepPipeline::domainOf", N);
    for (int d = 0; d < D; ++d)
      for (int n = start_(d); n < start_(d + 1); ++n) domainOf(n) = d;
    // Forward: domain d' must have swept its rows up to the latest earlier partner (count
    // local + 1); backward, which runs from the end: down to the first later one. Counted,
    // then filled.
    Kokkos::View<int**, Kokkos::LayoutRight, HostSpace> need("SweepPipeline::need", 2, D);
    int count[2] = {0, 0};
    for (const bool fill : {false, true}) {
      for (int s = 0; s < 2 && fill; ++s)
        waits_[s] = Waits("SweepPipeline::waits", count[s]), count[s] = 0;
      for (int n = 0; n < N; ++n) {
        const int i = items(n), d = domainOf(n);
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const int m = position(nbr(k)), dm = domainOf(m);
          if (dm == d) continue;
          const int local = m - start_(dm), size = start_(dm + 1) - start_(dm);
          if (rank(m) < rank(n))
            need(0, dm) = std::max(need(0, dm), local + 1);
          else
            need(1, dm) = std::max(need(1, dm), size - local);
        }
        for (int s = 0; s < 2; ++s)
          for (int dm = 0; dm < D; ++dm)
            if (need(s, dm) > 0) {
              if (fill) waits_[s](count[s]) = Wait{n, dm, need(s, dm)};
              ++count[s], need(s, dm) = 0;
            }
      }
    }
    byRank_ = HostInts("SweepPipeline::byRank", N);
    for (int n = 0; n < N; ++n) byRank_(rank(n)) = n;
    progress_ = std::shared_ptr<Progress[]>(new Progress[D]);
    seen_ = Seen("SweepPipeline::seen", D, (D + 7) / 8 * 8);  // rows of whole cache lines
    stride_ = N + 1;
  }

  int domains() const { return start_.extent(0) > 0 ? static_cast<int>(start_.extent(0)) - 1 : 0; }
  /// Whether a team of domains() host threads can run (else sweeps run in rank order).
  bool concurrent() const {
    return domains() > 1 && domains() <= Kokkos::DefaultHostExecutionSpace().concurrency();
  }
  /// Domain d's positions [first(d), first(d + 1)).
  int first(int d) const { return start_(d); }

  /// Thread d's counter to 0 before a launch's first sweep (a barrier must follow).
  void reset(int d) const {
    progress_[d].rows.store(0, std::memory_order_relaxed);
    for (int k = 0; k < domains(); ++k) seen_(d, k) = 0;
  }

  /// Thread d of a team of domains() threads: sweep number `sweep` (1, 2, … within the launch,
  /// the same in every thread) of domain d, f(n) at each position in order (descending: the
  /// reverse). Returns without a barrier: only domain d's rows are written.
  template <class F>
  void sweepDomain(int d, long long sweep, bool ascending, const F& f) const {
    const Waits& waits = waits_[ascending ? 0 : 1];
    const Wait *const first = waits.data(), *const last = first + waits.extent(0);
    const int begin = start_(d), end = start_(d + 1);
    const long long base = sweep * stride_;
    // The waits of domain d's rows, in its sweep order: the first at or after its start.
    const Wait* w = std::lower_bound(first, last, ascending ? begin : end, before);
    for (int k = 0; k < end - begin; ++k) {
      const int n = ascending ? begin + k : end - 1 - k;
      if (ascending)
        for (; w != last && w->row == n; ++w) wait(d, w->domain, base + w->rows);
      else
        for (; w != first && (w - 1)->row == n; --w) wait(d, (w - 1)->domain, base + (w - 1)->rows);
      f(n);
      progress_[d].rows.store(base + k + 1, std::memory_order_release);
    }
  }

  /// f(n) at every position, in one launch of domains() threads, or in rank order here.
  template <class F>
  void sweep(bool ascending, const char* label, const F& f) const {
    if (!concurrent()) {
      const int N = static_cast<int>(byRank_.extent(0));
      for (int r = 0; r < N; ++r) f(byRank_(ascending ? r : N - 1 - r));
      return;
    }
    Kokkos::parallel_for(label, HostTeam(1, domains()), [&](const Member& m) {
      reset(m.team_rank());
      m.team_barrier();
      sweepDomain(m.team_rank(), 1, ascending, f);
    });
  }

 private:
  struct Wait {
    int row;     ///< the position that waits
    int domain;  ///< for this domain
    int rows;    ///< to have swept this many rows
  };
  static bool before(const Wait& w, int n) { return w.row < n; }
  struct alignas(64) Progress {  // one cache line each: no false sharing between threads
    std::atomic<long long> rows{0};
  };
  using Waits = Kokkos::View<Wait*, HostSpace>;
  /// seen(d, d'): thread d's last reading of domain d''s counter (a row of cache lines each)
  using Seen = Kokkos::View<long long**, Kokkos::LayoutRight, HostSpace>;

  /// Thread d waits until `domain` has passed `target`. Counters only grow, so a reading that
  /// passed it stands: the shared line, which its owner writes at every row, is read only
  /// when the last reading falls short.
  void wait(int d, int domain, long long target) const {
    long long& seen = seen_(d, domain);
    for (int spins = 0; seen < target; ++spins) {
      seen = progress_[domain].rows.load(std::memory_order_acquire);
      if (spins > 1000) std::this_thread::yield();  // an oversubscribed host: let it run
    }
  }

  HostInts start_;
  Waits waits_[2];   ///< forward, backward; by row
  HostInts byRank_;  ///< the positions in rank order
  std::shared_ptr<Progress[]> progress_;
  Seen seen_;
  long long stride_ = 1;
};

}  // namespace shearjam
