// SPDX-License-Identifier: BSD-3-Clause
// Kokkos Kernels against the hand-written kernels it could replace (issue 33; results in
// perf/NOTES.md, "Kokkos Kernels where it serves"), on the reference state of BenchReference.hpp:
//   - distance-1 coloring of the neighbor graph: every KokkosGraph algorithm against the greedy
//     coloring of SweepOrder.hpp (colors, validity, the DILU PCG iterations of each order, time);
//   - the 6×6 diagonal blocks inverted by KokkosBatched's SerialLU + SerialInverseLU (3.4 has no
//     batched Cholesky) against invertSpd6, in the same parallel_reduce;
//   - the CG's BLAS-1 loops that are not fused with other work against KokkosBlas on the same
//     6N × ncol Views (rank 2: KokkosBlas works per column, coefficients as rank-1 Views).
#include <KokkosBatched_InverseLU_Decl.hpp>
#include <KokkosBatched_LU_Decl.hpp>
#include <KokkosBatched_LU_Serial_Impl.hpp>
#include <KokkosBlas1_axpby.hpp>
#include <KokkosBlas1_dot.hpp>
#include <KokkosBlas1_update.hpp>
#include <KokkosGraph_Distance1Color.hpp>
#include <KokkosKernels_Handle.hpp>

#include "BenchReference.hpp"
#include "neighbors/SweepOrder.hpp"
#include "solver/SymmetricGaussSeidel.hpp"

using namespace shearjam;
using namespace shearjam::bench;

namespace {

// ---- Coloring -------------------------------------------------------------------------------

using KkHandle = KokkosKernels::Experimental::KokkosKernelsHandle<int, int, double, ExecSpace,
                                                                  MemSpace, MemSpace>;
// range(1) of BM_Coloring: −1 ours, else an index into these (COLORING_DEFAULT is VB on OpenMP).
const KokkosGraph::ColoringAlgorithm kAlgorithms[] = {
    KokkosGraph::COLORING_DEFAULT, KokkosGraph::COLORING_SERIAL, KokkosGraph::COLORING_VB,
    KokkosGraph::COLORING_VBBIT,   KokkosGraph::COLORING_VBCS,   KokkosGraph::COLORING_VBD,
    KokkosGraph::COLORING_VBDBIT,  KokkosGraph::COLORING_EB};
const char* const kAlgorithmNames[] = {
    "KokkosGraph default", "KokkosGraph SERIAL", "KokkosGraph VB",     "KokkosGraph VBBIT",
    "KokkosGraph VBCS",    "KokkosGraph VBD",    "KokkosGraph VBDBIT", "KokkosGraph EB"};

/// Ours, as greedyColoring runs it up to the colors (the host copies are free on host spaces).
int greedyColorsOf(const NeighborList& list, int N, HostInts& color) {
  const auto offsets = Kokkos::create_mirror_view_and_copy(HostSpace(), list.offsets);
  const auto nbr = Kokkos::create_mirror_view_and_copy(HostSpace(), list.neighbors);
  HostInts all("bench::all", N);
  color = HostInts("bench::color", N);
  Kokkos::deep_copy(all, 1);
  return detail::greedyColors(offsets, nbr, all, color);
}

/// KokkosGraph's coloring (colors 1, 2, ...); with `color`, also copied there as 0, 1, ...
int kokkosColors(const NeighborList& list, int N, KokkosGraph::ColoringAlgorithm algorithm,
                 HostInts* color) {
  KkHandle handle;
  handle.create_graph_coloring_handle(algorithm);
  const auto entries = Kokkos::subview(list.neighbors, std::make_pair(0, list.pairs));
  KokkosGraph::Experimental::graph_color(&handle, N, N, list.offsets, entries);
  auto* gc = handle.get_graph_coloring_handle();
  const int colors = gc->get_num_colors();
  if (color) {
    const auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), gc->get_vertex_colors());
    *color = HostInts("bench::color", N);
    for (int i = 0; i < N; ++i) (*color)(i) = h(i) - 1;
  }
  handle.destroy_graph_coloring_handle();
  return colors;
}

/// Every particle has a color in [0, colors) that none of its neighbors has.
bool validColoring(const NeighborList& list, const HostInts& color, int colors) {
  const auto offsets = Kokkos::create_mirror_view_and_copy(HostSpace(), list.offsets);
  const auto nbr = Kokkos::create_mirror_view_and_copy(HostSpace(), list.neighbors);
  for (int i = 0; i + 1 < static_cast<int>(offsets.extent(0)); ++i) {
    if (color(i) < 0 || color(i) >= colors) return false;
    for (int k = offsets(i); k < offsets(i + 1); ++k)
      if (nbr(k) != i && color(nbr(k)) == color(i)) return false;
  }
  return true;
}

/// PCG iterations of the reference solve with DILU over the order of these colors (colors
/// only, the GPU's order; textbook PCG): the order changes the preconditioner.
int diluIterations(Reference& r, const HostInts& color, int colors) {
  const int N = static_cast<int>(color.extent(0));
  HostInts items("bench::items", N), start("bench::start", colors + 1);
  detail::appendColors(color, colors, items, 0, start, 0);
  SymmetricGaussSeidel S;
  S.domains = 0;
  S.update(r.op);  // the greedy order, replaced here (same list and layout: the next keeps it)
  S.order = detail::finishOrder(0, false, items, start);
  S.classStarts = View1<int>("bench::classStarts", colors + 1);
  Kokkos::deep_copy(S.classStarts, S.order.start);
  S.listByPosition(N);
  S.update(r.op);
  Kokkos::deep_copy(r.x, 0.0);
  return conjugateGradient(r.op, S, r.b, r.x, r.params.solver.tolerance,
                           static_cast<int>(r.params.solver.max_iterations), r.work)
      .iterations;
}

/// Equal color arrays.
bool sameColors(const HostInts& a, const HostInts& b) {
  for (int i = 0; i < static_cast<int>(a.extent(0)); ++i)
    if (a(i) != b(i)) return false;
  return true;
}

struct ColoringCounts {
  int colors = 0, iterations = 0;
  bool valid = false;
  bool repeatable = true;  ///< ten more colorings gave the same colors (a restart's order)
  bool same = false;       ///< the same colors as ours
};
std::map<std::pair<int, int>, ColoringCounts> coloringCounts;  // by (N, range(1)): once each

void BM_Coloring(benchmark::State& state) {
  // Distance-1 coloring of the reference neighbor graph (every particle; on GPUs the sweep order
  // is these colors, on host threads the colored interface): range(1) = −1 ours, else
  // kAlgorithms[range(1)]. The time covers the handle and the color array, as a rebuild would.
  Reference& r = reference(static_cast<int>(state.range(0)));
  const int N = static_cast<int>(r.op.radius.extent(0)), which = static_cast<int>(state.range(1));
  const NeighborList& list = r.op.list;
  const auto colorsOf = [&](HostInts& color) {
    return which < 0 ? greedyColorsOf(list, N, color)
                     : kokkosColors(list, N, kAlgorithms[which], &color);
  };
  ColoringCounts& counts = coloringCounts[{N, which}];
  if (counts.colors == 0) {
    HostInts color, again, mine;
    counts.colors = colorsOf(color);
    counts.valid = validColoring(list, color, counts.colors);
    for (int k = 0; k < 10; ++k) colorsOf(again), counts.repeatable &= sameColors(again, color);
    greedyColorsOf(list, N, mine);
    counts.same = sameColors(color, mine);
    if (counts.valid) counts.iterations = diluIterations(r, color, counts.colors);
  }
  if (!counts.valid) return state.SkipWithError("the coloring gives two neighbors one color");
  for (auto _ : state) {
    HostInts color;
    benchmark::DoNotOptimize(which < 0 ? greedyColorsOf(list, N, color)
                                       : kokkosColors(list, N, kAlgorithms[which], nullptr));
    Kokkos::fence();
  }
  counters(state, r);
  state.counters["colors"] = counts.colors;
  state.counters["dilu_pcg_iterations"] = counts.iterations;
  state.counters["repeatable"] = counts.repeatable;
  state.counters["same_as_ours"] = counts.same;
  state.SetLabel(which < 0 ? "ours (greedy, index order)" : kAlgorithmNames[which]);
}

// ---- 6×6 inverses ---------------------------------------------------------------------------

using Unmanaged = Kokkos::MemoryTraits<Kokkos::Unmanaged>;
using Block6 = Kokkos::View<double[6][6], Kokkos::LayoutRight, Kokkos::AnonymousSpace, Unmanaged>;
using Work36 = Kokkos::View<double[36], Kokkos::AnonymousSpace, Unmanaged>;

/// In = a copy of the diagonal blocks, out = their inverses by `variant`: 0 invertSpd6
/// (BlockJacobi::update's loop), 1 KokkosBatched LU + InverseLU unblocked on a local copy,
/// 2 the same blocked, 3 unblocked in place on the output View's block. Returns the blocks
/// with a pivot that is not positive (not SPD: the same test as invertSpd6's).
int invertBlocks(int variant, const BlockMatrices& in, const BlockMatrices& out) {
  using namespace KokkosBatched;
  int failures = 0;
  Kokkos::parallel_reduce(
      "bench::invert6", RangePolicy(0, static_cast<int>(in.extent(0))),
      KOKKOS_LAMBDA(const int i, int& bad) {
        double m[6][6], w[36];
        for (int q = 0; q < 6; ++q)
          for (int s = 0; s < 6; ++s) m[q][s] = in(i, q, s);
        if (variant == 0) {
          if (!invertSpd6(m)) return void(++bad);
        } else if (variant < 3) {
          const Block6 A(&m[0][0]);
          const Work36 W(w);
          if (variant == 1) SerialLU<Algo::LU::Unblocked>::invoke(A);
          if (variant == 2) SerialLU<Algo::LU::Blocked>::invoke(A);
          for (int q = 0; q < 6; ++q)
            if (!(m[q][q] > 0)) return void(++bad);
          if (variant == 1) SerialInverseLU<Algo::InverseLU::Unblocked>::invoke(A, W);
          if (variant == 2) SerialInverseLU<Algo::InverseLU::Blocked>::invoke(A, W);
        } else {
          for (int q = 0; q < 6; ++q)
            for (int s = 0; s < 6; ++s) out(i, q, s) = m[q][s];
          const auto A = Kokkos::subview(out, i, Kokkos::ALL(), Kokkos::ALL());
          SerialLU<Algo::LU::Unblocked>::invoke(A);
          for (int q = 0; q < 6; ++q)
            if (!(A(q, q) > 0)) return void(++bad);
          SerialInverseLU<Algo::InverseLU::Unblocked>::invoke(A, Work36(w));
          return;
        }
        for (int q = 0; q < 6; ++q)
          for (int s = 0; s < 6; ++s) out(i, q, s) = m[q][s];
      },
      failures);
  return failures;
}

/// max over blocks of max|a − b| / max|b| (b: the reference inverse), and of max|B a − I|.
std::pair<double, double> compareInverses(const BlockMatrices& B, const BlockMatrices& a,
                                          const BlockMatrices& b) {
  double diff = 0, residual = 0;
  Kokkos::parallel_reduce(
      "bench::compare6", RangePolicy(0, static_cast<int>(B.extent(0))),
      KOKKOS_LAMBDA(const int i, double& m) {
        double d = 0, size = 0;
        for (int q = 0; q < 6; ++q)
          for (int s = 0; s < 6; ++s)
            d = math::max(d, math::fabs(a(i, q, s) - b(i, q, s))),
            size = math::max(size, math::fabs(b(i, q, s)));
        m = math::max(m, d / size);
      },
      Kokkos::Max<double>(diff));
  Kokkos::parallel_reduce(
      "bench::residual6", RangePolicy(0, static_cast<int>(B.extent(0))),
      KOKKOS_LAMBDA(const int i, double& m) {
        for (int q = 0; q < 6; ++q)
          for (int s = 0; s < 6; ++s) {
            double t = q == s ? -1.0 : 0.0;
            for (int u = 0; u < 6; ++u) t += B(i, q, u) * a(i, u, s);
            m = math::max(m, math::fabs(t));
          }
      },
      Kokkos::Max<double>(residual));
  return {diff, residual};
}

const char* const kInverseNames[] = {
    "invertSpd6 (Cholesky)", "KokkosBatched SerialLU+SerialInverseLU unblocked, local copy",
    "KokkosBatched blocked, local copy", "KokkosBatched unblocked, in place in the View"};

void BM_Invert6(benchmark::State& state) {
  // The N diagonal blocks of the reference operator inverted by variant range(1)
  // (invertBlocks); checked against invertSpd6's inverses (relative, per block).
  Reference& r = reference(static_cast<int>(state.range(0)));
  const int N = static_cast<int>(r.op.radius.extent(0)), variant = static_cast<int>(state.range(1));
  BlockMatrices diag("bench::diag", N), inv("bench::inv", N), ours("bench::ours", N);
  r.op.diagonalBlocks(diag);
  int failures = 0;
  for (auto _ : state) benchmark::DoNotOptimize(failures = invertBlocks(variant, diag, inv));
  if (failures > 0) return state.SkipWithError("a diagonal block was not positive definite");
  invertBlocks(0, diag, ours);
  const auto [diff, residual] = compareInverses(diag, inv, ours);
  if (!(diff < 1e-12)) state.SkipWithError("the inverse differs from invertSpd6's");
  counters(state, r);
  state.counters["rel_diff"] = diff;
  state.counters["max_BX_minus_I"] = residual;
  state.SetLabel(kInverseNames[variant]);
}

// ---- BLAS-1 ---------------------------------------------------------------------------------

enum Blas1 { kNorms, kResidual, kUpdate, kDirection };
const char* const kBlas1Names[] = {"|b|^2 per column (CG::bnorm)", "r = b - Ap (CG::residual)",
                                   "x += a p, r -= a Ap (CG::update)",
                                   "p = z + b p (CG::direction)"};

/// The vectors and per-column scalars of one CG iteration, 6N × ncol.
struct Blas1Vectors {
  View2<double> b, Ap, x, r, p, z;
  ColumnScalars alpha, beta;
  HostSums sums{"bench::sums", kMaxColumns};
  // KokkosBlas takes per-column coefficients and results as Views (α and β filled from the host
  // in every call, as the solver's would be); 3.4's rank-2 axpby takes both coefficients as
  // Views or both as scalars, so the unit one is a View of ones.
  View1<double> alphaView, minusAlphaView, betaView, ones, dots;

  Blas1Vectors(int n, int ncol)
      : b(testVector(n, ncol)),
        Ap(testVector(n, ncol)),
        x(testVector(n, ncol)),
        r(testVector(n, ncol)),
        p(testVector(n, ncol)),
        z(testVector(n, ncol)),
        alphaView("bench::alpha", ncol),
        minusAlphaView("bench::minusAlpha", ncol),
        betaView("bench::beta", ncol),
        ones("bench::ones", ncol),
        dots("bench::dots", ncol) {
    Kokkos::deep_copy(ones, 1.0);
    for (int c = 0; c < ncol; ++c) alpha.v[c] = 0.3 + 0.1 * c, beta.v[c] = 0.5 + 0.1 * c;
  }
};

/// Copies the first `ncol` of `s` into the View v (through a host mirror: a copy on GPUs).
void fill(const View1<double>& v, const ColumnScalars& s, double sign) {
  const auto h = Kokkos::create_mirror_view(v);
  for (int c = 0; c < static_cast<int>(v.extent(0)); ++c) h(c) = sign * s.v[c];
  Kokkos::deep_copy(v, h);
}

/// One call of loop `op`: ours (ConjugateGradient.hpp's own loops), or KokkosBlas's.
void blas1(Blas1 op, bool kokkos, Blas1Vectors& v) {
  const int n = static_cast<int>(v.b.extent(0)), ncol = static_cast<int>(v.b.extent(1));
  const View2<double> b = v.b, Ap = v.Ap, x = v.x, r = v.r, p = v.p, z = v.z;
  const ColumnScalars alpha = v.alpha, beta = v.beta;
  const HostSums sums = Kokkos::subview(v.sums, std::make_pair(0, ncol));
  if (kokkos) {
    if (op == kNorms) KokkosBlas::dot(v.dots, b, b), Kokkos::deep_copy(sums, v.dots);
    if (op == kResidual) KokkosBlas::update(1.0, b, -1.0, Ap, 0.0, r);
    if (op == kUpdate) {
      fill(v.alphaView, alpha, 1), fill(v.minusAlphaView, alpha, -1);
      KokkosBlas::axpby(v.alphaView, p, v.ones, x);
      KokkosBlas::axpby(v.minusAlphaView, Ap, v.ones, r);
    }
    if (op == kDirection) fill(v.betaView, beta, 1), KokkosBlas::axpby(v.ones, z, v.betaView, p);
  } else {
    if (op == kNorms) squaredNorms("CG::bnorm", b, sums);
    if (op == kResidual) forColumns<CgResidual>("CG::residual", n, ncol, r, b, Ap);
    if (op == kUpdate) forColumns<CgUpdate>("CG::update", n, ncol, x, r, p, Ap, alpha);
    if (op == kDirection) forColumns<CgDirection>("CG::direction", n, ncol, p, z, beta);
  }
  Kokkos::fence();
}

/// max|a − b| / max|b| over every entry.
double relativeDifference(const View2<double>& a, const View2<double>& b) {
  const auto ha = Kokkos::create_mirror_view_and_copy(HostSpace(), a);
  const auto hb = Kokkos::create_mirror_view_and_copy(HostSpace(), b);
  double diff = 0, size = 0;
  for (int k = 0; k < static_cast<int>(a.extent(0)); ++k)
    for (int c = 0; c < static_cast<int>(a.extent(1)); ++c)
      diff = std::max(diff, std::fabs(ha(k, c) - hb(k, c))),
      size = std::max(size, std::fabs(hb(k, c)));
  return diff / size;
}

void BM_Blas1(benchmark::State& state) {
  // Loop range(2) (Blas1) on 6N × range(1) Views: range(3) = 0 ours, 1 KokkosBlas; checked
  // once against the other on fresh vectors.
  Reference& r = reference(static_cast<int>(state.range(0)));
  const int n = r.op.rows(), ncol = static_cast<int>(state.range(1));
  const Blas1 op = static_cast<Blas1>(state.range(2));
  const bool kokkos = state.range(3) == 1;
  Blas1Vectors v(n, ncol);
  for (auto _ : state) blas1(op, kokkos, v);
  Blas1Vectors mine(n, ncol), other(n, ncol);
  blas1(op, kokkos, mine), blas1(op, !kokkos, other);
  double diff = 0;
  for (int c = 0; c < ncol && op == kNorms; ++c)
    diff = std::max(diff, std::fabs(mine.sums(c) - other.sums(c)) / other.sums(c));
  diff = std::max({diff, relativeDifference(mine.x, other.x), relativeDifference(mine.r, other.r),
                   relativeDifference(mine.p, other.p)});
  if (!(diff < 1e-13)) state.SkipWithError("KokkosBlas and the hand-written loop differ");
  counters(state, r);
  state.counters["ncol"] = ncol;
  state.counters["rel_diff"] = diff;
  state.SetLabel(std::string(kBlas1Names[op]) + (kokkos ? ", KokkosBlas" : ", ours"));
}

}  // namespace

BENCHMARK(BM_Coloring)
    ->ArgsProduct({{500, 2000}, {-1, 0, 1, 2, 3, 4, 5, 6, 7}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Invert6)->ArgsProduct({{500, 2000}, {0, 1, 2, 3}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Blas1)
    ->ArgsProduct({{500, 2000}, {1, 2}, {kNorms, kResidual, kUpdate, kDirection}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);
