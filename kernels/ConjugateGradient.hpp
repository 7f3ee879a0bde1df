#pragma once
/// \file ConjugateGradient.hpp
/// Preconditioned conjugate gradients on several right-hand sides at once (one operator pass
/// serves every column). Reductions through Kokkos Kernels BLAS-1 (KokkosBlas::dot), one
/// scalar pair (α, β) per column; a column stops updating once it has converged.
#include <KokkosBlas1_dot.hpp>

#include "KokkosCompat.hpp"
#include "Spaces.hpp"

namespace shearjam {

struct CgResult {
  int iterations = 0;
  double residual = 0;  ///< largest relative residual |r|/|b| over the columns
  bool converged = false;
};

/// Work vectors, kept between solves so a time step allocates nothing.
struct CgWorkspace {
  View2<double> r, z, p, Ap;
  void resize(int n, int ncol) {
    if (static_cast<int>(r.extent(0)) == n && static_cast<int>(r.extent(1)) == ncol) return;
    r = View2<double>("CG::r", n, ncol), z = View2<double>("CG::z", n, ncol);
    p = View2<double>("CG::p", n, ncol), Ap = View2<double>("CG::Ap", n, ncol);
  }
};

/// Solves A x = b for every column of b; x holds the initial guess on entry (warm start).
template <class Operator, class Preconditioner>
CgResult conjugateGradient(const Operator& A, const Preconditioner& M, const View2<double>& b,
                           const View2<double>& x, double tolerance, int maxIterations,
                           CgWorkspace& work) {
  const int n = static_cast<int>(b.extent(0)), ncol = static_cast<int>(b.extent(1));
  work.resize(n, ncol);
  const View2<double> r = work.r, z = work.z, p = work.p, Ap = work.Ap;
  View1<double> dots("CG::dots", ncol);
  auto hostDots = Kokkos::create_mirror_view(dots);
  auto columnDots = [&](const View2<double>& u, const View2<double>& v) {
    KokkosBlas::dot(dots, u, v);
    Kokkos::deep_copy(hostDots, dots);
    return hostDots;
  };
  using HostVector = Kokkos::View<double*, HostSpace>;
  HostVector bnorm("CG::bnorm", ncol), rz("CG::rz", ncol);
  Kokkos::View<bool*, HostSpace> active("CG::active", ncol);
  auto bb = columnDots(b, b);
  for (int c = 0; c < ncol; ++c) {
    bnorm(c) = math::sqrt(bb(c));
    if (bnorm(c) == 0) Kokkos::deep_copy(Kokkos::subview(x, Kokkos::ALL(), c), 0.0);  // x = 0
  }

  A.apply(x, Ap);
  Kokkos::parallel_for(
      "CG::residual", RangePolicy(0, n), KOKKOS_LAMBDA(const int i) {
        for (int c = 0; c < ncol; ++c) r(i, c) = b(i, c) - Ap(i, c);
      });
  M.apply(r, z);
  Kokkos::deep_copy(p, z);
  auto rzHost = columnDots(r, z);
  for (int c = 0; c < ncol; ++c) rz(c) = rzHost(c);

  View1<double> a("CG::alpha", ncol), bt("CG::beta", ncol);
  auto aHost = Kokkos::create_mirror_view(a), btHost = Kokkos::create_mirror_view(bt);
  CgResult result;
  for (int it = 0;; ++it) {
    auto rr = columnDots(r, r);
    result.residual = 0;
    bool any = false;
    for (int c = 0; c < ncol; ++c) {
      const double rel = bnorm(c) > 0 ? math::sqrt(rr(c)) / bnorm(c) : 0;
      result.residual = math::max(result.residual, rel);
      active(c) = rel > tolerance;
      any = any || active(c);
    }
    result.iterations = it;
    if (!any) {
      result.converged = true;
      return result;
    }
    if (it >= maxIterations) return result;

    A.apply(p, Ap);
    auto pAp = columnDots(p, Ap);
    for (int c = 0; c < ncol; ++c) aHost(c) = active(c) && pAp(c) > 0 ? rz(c) / pAp(c) : 0;
    Kokkos::deep_copy(a, aHost);
    Kokkos::parallel_for(
        "CG::update", RangePolicy(0, n), KOKKOS_LAMBDA(const int i) {
          for (int c = 0; c < ncol; ++c) {
            x(i, c) += a(c) * p(i, c);
            r(i, c) -= a(c) * Ap(i, c);
          }
        });
    M.apply(r, z);
    auto rzNew = columnDots(r, z);
    for (int c = 0; c < ncol; ++c) {
      btHost(c) = rz(c) != 0 ? rzNew(c) / rz(c) : 0;
      rz(c) = rzNew(c);
    }
    Kokkos::deep_copy(bt, btHost);
    Kokkos::parallel_for(
        "CG::direction", RangePolicy(0, n), KOKKOS_LAMBDA(const int i) {
          for (int c = 0; c < ncol; ++c) p(i, c) = z(i, c) + bt(c) * p(i, c);
        });
  }
}

/// One-off solve with its own work vectors.
template <class Operator, class Preconditioner>
CgResult conjugateGradient(const Operator& A, const Preconditioner& M, const View2<double>& b,
                           const View2<double>& x, double tolerance, int maxIterations) {
  CgWorkspace work;
  return conjugateGradient(A, M, b, x, tolerance, maxIterations, work);
}

}  // namespace shearjam
