// SPDX-License-Identifier: BSD-3-Clause
// The PCG initial guess (sim/WarmStart): the line through the last two solutions, clamped.
#include <gtest/gtest.h>

#include "sim/WarmStart.hpp"

using namespace shearjam;

namespace {
View2<double> column(double v) {
  View2<double> x("x", 1, 1);
  Kokkos::deep_copy(x, v);
  return x;
}
double value(const View2<double>& x) {
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), x);
  return h(0, 0);
}
/// A "solve" at time t that finds v.
void solve(WarmStart& w, const View2<double>& x, double t, double v) {
  w.guess(x, t);
  Kokkos::deep_copy(x, v);
  w.solved(t);
}
}  // namespace

TEST(WarmStart, ExtrapolatesTheLineThroughTheLastTwoSolutionsClampedAtTwo) {
  WarmStart w(choice::WarmStart::Extrapolate);
  const View2<double> x = column(0);
  solve(w, x, 0.0, 1.0);
  w.guess(x, 1.0);
  EXPECT_EQ(value(x), 1.0);  // one solution: its own value
  Kokkos::deep_copy(x, 3.0), w.solved(1.0);
  w.guess(x, 1.0);
  EXPECT_EQ(value(x), 3.0);  // the same time again: unchanged
  w.guess(x, 2.0);
  EXPECT_DOUBLE_EQ(value(x), 5.0);  // 3 + (3 − 1)(2 − 1)/(1 − 0)
  Kokkos::deep_copy(x, 4.0), w.solved(2.0);
  w.guess(x, 12.0);
  EXPECT_DOUBLE_EQ(value(x), 6.0);  // ratio 10 clamped at 2: 4 + 2 (4 − 3)
}

TEST(WarmStart, ARedoneStepKeepsOnlyItsFirstSolution) {
  WarmStart w(choice::WarmStart::Extrapolate);
  const View2<double> x = column(0);
  solve(w, x, 0.0, 1.0);
  solve(w, x, 1.0, 3.0);
  w.restart(1.0);  // the caller restored x = 3, the step's first solution
  w.guess(x, 2.0);
  EXPECT_EQ(value(x), 3.0);  // no line through a rejected solution
}

TEST(WarmStart, PreviousStartsFromTheLastSolution) {
  WarmStart w(choice::WarmStart::Previous);
  const View2<double> x = column(0);
  solve(w, x, 0.0, 1.0);
  solve(w, x, 1.0, 3.0);
  w.guess(x, 2.0);
  EXPECT_EQ(value(x), 3.0);
}

TEST(WarmStart, ItsHistoryResumesFromACheckpoint) {
  WarmStart a(choice::WarmStart::Extrapolate), b(choice::WarmStart::Extrapolate);
  const View2<double> x = column(0), y = column(0);
  solve(a, x, 0.0, 1.0);
  solve(a, x, 1.0, 3.0);
  a.guess(x, 2.0);  // x = 5, the guess; the history holds 3 and the time 1
  Kokkos::deep_copy(x, 4.0), a.solved(2.0);
  b.setHistory(a.history(), y);
  Kokkos::deep_copy(y, 4.0);
  a.guess(x, 3.0), b.guess(y, 3.0);
  EXPECT_DOUBLE_EQ(value(x), 5.0);
  EXPECT_EQ(value(x), value(y));
}
