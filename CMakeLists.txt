# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.16)
project(shearjam VERSION 0.1.0 LANGUAGES C CXX) # C: FindHDF5 probes with a C compiler

# Release with warnings unless the user says otherwise.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(SHEARJAM_ENABLE_MPI "Spread sweeps over MPI ranks" ON)
option(SHEARJAM_ENABLE_TESTS "Build the GoogleTest suite" ON)
option(SHEARJAM_ENABLE_PERF "Build the benchmarks in perf/" ON)
# libFuzzer harnesses of the input readers (fuzz/; clang only): scripts/check-sanitizers.sh.
option(SHEARJAM_FUZZ "Build the libFuzzer harnesses in fuzz/ (needs clang)" OFF)
# -march=native made the solves 15% faster on this machine (perf/NOTES.md); turn it off for
# binaries that must run on another CPU than the one that builds them.
option(SHEARJAM_NATIVE "Tune for the building machine's CPU (-march=native)" ON)

include(cmake/Dependencies.cmake)
include(GNUInstallDirs)
set(SHEARJAM_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/shearjam)
set(SHEARJAM_KERNELS_INCLUDEDIR ${SHEARJAM_INCLUDEDIR}/kernels)
set(SHEARJAM_ANALYSIS_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/shearjam/analysis)

# kernels/: header-only device code (no I/O, no MPI, no exceptions). Warnings and -march=native
# are this build's choice, not passed on to projects that use the installed package.
add_library(shearjam_kernels INTERFACE)
target_include_directories(shearjam_kernels INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/kernels> $<INSTALL_INTERFACE:${SHEARJAM_KERNELS_INCLUDEDIR}>)
# Kokkos Kernels is linked only where it is used: shearjam_kernel_bench, which measures it against
# our kernels (perf/AlternativeBenchmarks.cpp, perf/KokkosKernelsBenchmarks.cpp).
target_link_libraries(shearjam_kernels INTERFACE Kokkos::kokkos)
target_compile_options(shearjam_kernels INTERFACE
  $<BUILD_INTERFACE:$<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -Wshadow>>)
if(SHEARJAM_NATIVE)
  target_compile_options(shearjam_kernels INTERFACE
    $<BUILD_INTERFACE:$<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-march=native>>)
endif()

add_subdirectory(src)
include(cmake/Install.cmake)
if(SHEARJAM_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SHEARJAM_ENABLE_PERF)
  add_subdirectory(perf)
endif()
if(SHEARJAM_FUZZ)
  add_subdirectory(fuzz)
endif()
