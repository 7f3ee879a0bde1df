# SPDX-License-Identifier: BSD-3-Clause
# Benchmarks (speed and memory targets live here, never in unit tests):
#   shearjam_kernel_bench  Google Benchmark micro-benchmarks of each kernel
#   shearjam_throughput    end-to-end seconds per unit strain of the reference case
add_executable(shearjam_kernel_bench KernelBenchmarks.cpp AlternativeBenchmarks.cpp
  KokkosKernelsBenchmarks.cpp)
target_link_libraries(shearjam_kernel_bench PRIVATE shearjam_core benchmark::benchmark
  ${SHEARJAM_KOKKOSKERNELS_TARGET})
add_executable(shearjam_throughput Throughput.cpp)
target_link_libraries(shearjam_throughput PRIVATE shearjam_core)
