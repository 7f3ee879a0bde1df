// SPDX-License-Identifier: BSD-3-Clause
// The compatibility shim and space aliases: device math equals std math; ScatterAdd sums exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "KokkosCompat.hpp"
#include "Shell.hpp"
#include "core/Spaces.hpp"
#include "sim/Version.hpp"

using namespace shearjam;

// Kernels live in free functions: nvcc rejects extended lambdas inside TEST bodies.
namespace {
void launchMath(const View1<double>& out, int n) {
  Kokkos::parallel_for(
      "CompatTest::math", RangePolicy(0, n), KOKKOS_LAMBDA(const int i) {
        const double x = 0.1 + 0.37 * i;
        out(5 * i + 0) = math::sqrt(x);
        out(5 * i + 1) = math::exp(-x);
        out(5 * i + 2) = math::log(x);
        out(5 * i + 3) = math::fabs(-x);
        out(5 * i + 4) = math::min(x, 3.0) + math::max(x, 3.0);
      });
}
void launchScatter(View1<long> hist, int bins, int n) {
  ScatterAdd<View1<long>> scatter(hist);
  Kokkos::parallel_for(
      "CompatTest::scatter", RangePolicy(0, n), KOKKOS_LAMBDA(const int i) {
        auto access = scatter.access();
        access(i % bins) += 1;
      });
  Kokkos::Experimental::contribute(hist, scatter);
}
}  // namespace

TEST(Compat, DeviceMathMatchesStd) {
  const int n = 64;
  View1<double> out("CompatTest::out", 5 * n);
  launchMath(out, n);
  auto host = Kokkos::create_mirror_view_and_copy(HostSpace(), out);
  for (int i = 0; i < n; ++i) {
    const double x = 0.1 + 0.37 * i;
    EXPECT_DOUBLE_EQ(host(5 * i + 0), std::sqrt(x));
    EXPECT_DOUBLE_EQ(host(5 * i + 1), std::exp(-x));
    EXPECT_DOUBLE_EQ(host(5 * i + 2), std::log(x));
    EXPECT_DOUBLE_EQ(host(5 * i + 3), x);
    EXPECT_DOUBLE_EQ(host(5 * i + 4), std::min(x, 3.0) + std::max(x, 3.0));
  }
}

TEST(Compat, ScatterAddCountsEveryContribution) {
  const int bins = 7, n = 10007;
  View1<long> hist("CompatTest::hist", bins);
  launchScatter(hist, bins, n);
  auto host = Kokkos::create_mirror_view_and_copy(HostSpace(), hist);
  for (int b = 0; b < bins; ++b) EXPECT_EQ(host(b), n / bins + (b < n % bins ? 1 : 0));
}

TEST(Compat, ThreadsMatchEnvironment) {
  if (const char* env = std::getenv("OMP_NUM_THREADS")) {
    EXPECT_EQ(hostConcurrency(), std::atoi(env));
  }
  EXPECT_GE(kokkosVersionNumber(), 30400);
}

// Kokkos 3.4 reads only --kokkos-threads=N, 4.4+ only --kokkos-num-threads=N (and runs with the
// default count after a warning): shearjam takes either. 3 threads: neither ctest's
// OMP_NUM_THREADS (1 or 2) nor this machine's default.
TEST(Compat, EitherThreadFlagSpellingSetsTheThreads) {
  if (std::string(Kokkos::DefaultHostExecutionSpace::name()) == "Serial")
    GTEST_SKIP() << "a Serial host space runs one thread whatever the flag";
  for (const char* flag : {"--kokkos-threads=3", "--kokkos-num-threads=3"}) {
    const test::Outcome r = test::shell(std::string(flag) + " --version");
    EXPECT_EQ(r.status, 0) << flag;
    EXPECT_NE(r.output.find("host threads: 3\n"), std::string::npos) << flag << "\n" << r.output;
  }
  EXPECT_EQ(kokkosArgument("--kokkos-disable-warnings"), "--kokkos-disable-warnings");
}
