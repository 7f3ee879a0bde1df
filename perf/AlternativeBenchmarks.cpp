// SPDX-License-Identifier: BSD-3-Clause
// The design alternatives issue 8 asks to compare, each against the kernel the code keeps
// (results in perf/NOTES.md, "Ninth session"):
//   - an assembled CRS matrix (KokkosSparse::spmv; Kokkos Kernels 3.4 has no BsrMatrix) against
//     the matrix-free apply;
//   - a half neighbor list (each pair once, both rows scatter-added) against the full list
//     (each particle owns its row and writes only it);
//   - a fresh packing's particles at random labels against the same particles sorted by cell
//     (sortedByCell), and sorted and then sheared.
#include <KokkosSparse_CrsMatrix.hpp>
#include <KokkosSparse_spmv.hpp>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "BenchReference.hpp"

using namespace shearjam;
using namespace shearjam::bench;

namespace {

using Crs = KokkosSparse::CrsMatrix<double, int, DeviceType, void, int>;

/// R as a scalar CRS matrix: row 6i+q holds particle i's diagonal block, then one 6×6 block per
/// neighbor entry (zeros beyond ξ_max, so the pattern is the list's).
Crs assemble(const ResistanceOperator& op) {
  const int N = static_cast<int>(op.radius.extent(0)), n = 6 * N;
  const int nnz = 36 * (N + op.list.pairs);
  View1<int> rowMap("crs::rowMap", n + 1), cols("crs::cols", nnz);
  View1<double> vals("crs::vals", nnz);
  BlockMatrices diag("crs::diag", N);
  op.diagonalBlocks(diag);
  auto offsets = op.list.offsets;
  auto nbr = op.list.neighbors;
  auto p = op.pairs;
  Kokkos::parallel_for(
      "crs::assemble", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
        const int blocks = 1 + offsets(i + 1) - offsets(i);
        for (int q = 0; q < 6; ++q) {
          int e = 36 * (i + offsets(i)) + 6 * blocks * q;
          rowMap(6 * i + q) = e;
          for (int s = 0; s < 6; ++s, ++e) cols(e) = 6 * i + s, vals(e) = diag(i, q, s);
          for (int k = offsets(i); k < offsets(i + 1); ++k) {
            double b[6][6];
            p(k).coupling().crossBlock(b);
            for (int s = 0; s < 6; ++s, ++e) cols(e) = 6 * nbr(k) + s, vals(e) = b[q][s];
          }
        }
        if (i == N - 1) rowMap(n) = nnz;
      });
  return Crs("crs::R", n, n, nnz, vals, rowMap, cols);
}

/// max |a − b| / max |b| over the first column.
double relativeDifference(const View2<double>& a, const View2<double>& b) {
  double diff = 0, size = 0;
  Kokkos::parallel_reduce(
      "bench::difference", RangePolicy(0, static_cast<int>(a.extent(0))),
      KOKKOS_LAMBDA(const int k, double& m) { m = math::max(m, math::fabs(a(k, 0) - b(k, 0))); },
      Kokkos::Max<double>(diff));
  Kokkos::parallel_reduce(
      "bench::size", RangePolicy(0, static_cast<int>(b.extent(0))),
      KOKKOS_LAMBDA(const int k, double& m) { m = math::max(m, math::fabs(b(k, 0))); },
      Kokkos::Max<double>(size));
  return diff / size;
}

void BM_AssembleCrs(benchmark::State& state) {
  Reference& r = reference(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(assemble(r.op).nnz());
    Kokkos::fence();
  }
  counters(state, r);
}

void BM_CrsApply(benchmark::State& state) {
  // y = R x by KokkosSparse::spmv on the assembled matrix; checked against the matrix-free apply.
  Reference& r = reference(static_cast<int>(state.range(0)));
  const Crs R = assemble(r.op);
  const int n = r.op.rows();
  const View2<double> x = testVector(n);
  View2<double> y("bench::y", n, 1), yFree("bench::yFree", n, 1);
  const auto x1 = Kokkos::subview(x, Kokkos::ALL(), 0);
  const auto y1 = Kokkos::subview(y, Kokkos::ALL(), 0);
  for (auto _ : state) {
    KokkosSparse::spmv("N", 1.0, R, x1, 0.0, y1);
    Kokkos::fence();
  }
  r.op.apply(x, yFree);
  const double diff = relativeDifference(y, yFree);
  if (!(diff < 1e-12)) state.SkipWithError("the CRS product differs from the matrix-free apply");
  counters(state, r);
  state.counters["rel_diff"] = diff;
  state.counters["bytes_per_entry"] = 12.0 * R.nnz() / r.op.list.pairs;
}

/// The full list's entries with j > i: each pair once.
NeighborList halfList(const NeighborList& full, int N) {
  const auto offsets = Kokkos::create_mirror_view_and_copy(HostSpace(), full.offsets);
  const auto nbr = Kokkos::create_mirror_view_and_copy(HostSpace(), full.neighbors);
  HostInts start("half::offsets", N + 1), keep("half::neighbors", full.pairs);
  int e = 0;
  for (int i = 0; i < N; ++i) {
    for (int k = offsets(i); k < offsets(i + 1); ++k)
      if (nbr(k) > i) keep(e++) = nbr(k);
    start(i + 1) = e;
  }
  NeighborList half;
  half.pairs = e;
  half.offsets = View1<int>("half::offsets", N + 1);
  half.neighbors = View1<int>("half::neighbors", e);
  Kokkos::deep_copy(half.offsets, start);
  Kokkos::deep_copy(half.neighbors, Kokkos::subview(keep, Kokkos::make_pair(0, e)));
  return half;
}

void BM_HalfListGeometry(benchmark::State& state) {
  // The pair geometry on each pair once (range(1) = 1) or on both entries (0).
  Reference& r = reference(static_cast<int>(state.range(0)));
  const Configuration& c = r.sim->configuration();
  const int N = static_cast<int>(c.radius.extent(0));
  const NeighborList list = state.range(1) ? halfList(r.op.list, N) : r.op.list;
  PairGeometries geom;
  for (auto _ : state) {
    computePairGeometry(c.box, c.x, c.radius, list, geom);
    Kokkos::fence();
  }
  counters(state, r);
  state.SetLabel(state.range(1) ? "half list" : "full list");
}

void BM_HalfListApply(benchmark::State& state) {
  // y = R x from each pair once: row i from entry (i, j), row j from its mirror (j, i) (unequal
  // spheres: the two rows' coefficients differ), both scatter-added; checked against the
  // full list's apply.
  Reference& r = reference(static_cast<int>(state.range(0)));
  const int N = static_cast<int>(r.op.radius.extent(0)), n = 6 * N;
  const View2<double> x = testVector(n);
  View2<double> y("bench::y", n, 1), yFull("bench::yFull", n, 1);
  ScatterAdd<View2<double>> scatter(y);
  auto a = r.op.radius;
  auto offsets = r.op.list.offsets;
  auto nbr = r.op.list.neighbors;
  auto p = r.op.pairs;
  auto mirror = r.contacts.mirror;
  const double eta6 = r.op.sixPiEta;
  for (auto _ : state) {
    Kokkos::deep_copy(y, 0.0);  // contribute adds into y
    scatter.reset();
    Kokkos::parallel_for(
        "bench::halfApply", RangePolicy(0, N), KOKKOS_LAMBDA(const int i) {
          auto out = scatter.access();
          const Vec3 ui = load3(x, 6 * i, 0), wi = load3(x, 6 * i + 3, 0);
          Vec3 f = (eta6 * a(i)) * ui, t = ((4.0 / 3) * eta6 * a(i) * a(i) * a(i)) * wi;
          for (int k = offsets(i); k < offsets(i + 1); ++k) {
            const int j = nbr(k);
            if (j < i || !p(k).active()) continue;
            const Vec3 uj = load3(x, 6 * j, 0), wj = load3(x, 6 * j + 3, 0);
            Vec3 fi, ti, fj, tj;
            p(k).apply(ui - uj, wi, wj, fi, ti);
            p(mirror(k)).apply(uj - ui, wj, wi, fj, tj);
            f += fi, t += ti;
            const double vj[6] = {fj.x, fj.y, fj.z, tj.x, tj.y, tj.z};
            for (int q = 0; q < 6; ++q) out(6 * j + q, 0) += vj[q];
          }
          const double vi[6] = {f.x, f.y, f.z, t.x, t.y, t.z};
          for (int q = 0; q < 6; ++q) out(6 * i + q, 0) += vi[q];
        });
    Kokkos::Experimental::contribute(y, scatter);
    Kokkos::fence();
  }
  r.op.apply(x, yFull);
  const double diff = relativeDifference(y, yFull);
  if (!(diff < 1e-12)) state.SkipWithError("the half-list product differs from the full list's");
  counters(state, r);
  state.counters["rel_diff"] = diff;
}

/// A fresh packing of the reference case at N in one of three particle orders.
enum Order { kRandom, kSorted, kShearedAfterSorting };
const char* const kOrderNames[] = {"random labels", "sorted by cell",
                                   "sorted, then sheared affinely by strain 5"};

struct Packed {
  Configuration c;
  ResistanceOperator op;
  PairGeometries geom;
};

/// The generated packing (sorted by cell since the ninth session) relabelled at random,
/// sorted, or sorted and then moved affinely by strain 5 (x += 5 y in the Lees–Edwards box):
/// shear carries particles along x, away from the neighbors they were numbered next to.
Configuration ordered(const Configuration& generated, Order order, double width) {
  const int N = static_cast<int>(generated.radius.extent(0));
  std::vector<int> labels(N);
  std::iota(labels.begin(), labels.end(), 0);
  std::shuffle(labels.begin(), labels.end(), std::mt19937(7));
  const Configuration random = permuted(generated, labels);
  if (order == kRandom) return random;
  Configuration c = sortedByCell(random, width);
  if (order == kSorted) return c;
  const double strain = 5;
  c.box.shear(strain);
  auto hx = Kokkos::create_mirror_view_and_copy(HostSpace(), c.x);
  for (int i = 0; i < N; ++i) {
    const Vec3 r = c.box.wrap(Vec3{hx(i, 0) + strain * hx(i, 1), hx(i, 1), hx(i, 2)});
    hx(i, 0) = r.x, hx(i, 1) = r.y, hx(i, 2) = r.z;
  }
  Kokkos::deep_copy(c.x, hx);
  return c;
}

/// Built once per (N, order), and released before Kokkos finalizes.
std::map<std::pair<int, int>, std::unique_ptr<Packed>> packings;
std::map<int, Configuration> generated;

Packed& packed(int N, Order order) {
  auto& m = packings[{N, order}];
  if (!m) {
    if (packings.size() == 1)
      Kokkos::push_finalize_hook([] { packings.clear(), generated.clear(); });
    const Params params = referenceParams(N);
    if (!generated.count(N)) generated[N] = generatePacking(params.system);
    m = std::make_unique<Packed>();
    m->c = ordered(generated[N], order, 2 * params.system.size_ratio);
    m->op.radius = m->c.radius, m->op.sixPiEta = 1;
    buildNeighborList(m->c.box, m->c.x, m->c.radius, params.physics.lub_cutoff,
                      params.neighbor.skin, m->op.list);
    computePairGeometry(m->c.box, m->c.x, m->c.radius, m->op.list, m->geom);
    m->op.update(m->geom, params.physics.lub_cutoff, params.physics.lub_regularization);
  }
  return *m;
}

void BM_ParticleOrder(benchmark::State& state) {
  // One pass of the per-pair kernels every step runs (pair geometry, lubrication coefficients,
  // y = R x) on a fresh packing in the particle order range(1) (Order). The neighbor list is
  // built once (it is rebuilt every ~10 steps).
  const int N = static_cast<int>(state.range(0));
  const Order order = static_cast<Order>(state.range(1));
  Packed& k = packed(N, order);
  const Params params = referenceParams(N);
  View2<double> x("bench::x", 6 * N, 1), y("bench::y", 6 * N, 1);
  Kokkos::deep_copy(x, 1.0);
  for (auto _ : state) {
    computePairGeometry(k.c.box, k.c.x, k.c.radius, k.op.list, k.geom);
    k.op.update(k.geom, params.physics.lub_cutoff, params.physics.lub_regularization);
    k.op.apply(x, y);
    Kokkos::fence();
  }
  state.counters["N"] = N;
  state.counters["entries"] = k.op.list.pairs;
  state.counters["particles/s"] =
      benchmark::Counter(N, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(kOrderNames[order]);
}

}  // namespace

BENCHMARK(BM_AssembleCrs)->Arg(500)->Arg(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CrsApply)->Arg(500)->Arg(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HalfListGeometry)->ArgsProduct({{500, 2000}, {0, 1}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HalfListApply)->Arg(500)->Arg(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ParticleOrder)
    ->ArgsProduct({{16000, 128000}, {kRandom, kSorted, kShearedAfterSorting}})
    ->Unit(benchmark::kMillisecond);
