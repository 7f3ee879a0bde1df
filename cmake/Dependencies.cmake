# SPDX-License-Identifier: BSD-3-Clause
# Finds shearjam's dependencies. Kokkos: the prefix built by scripts/install-deps.sh unless the user
# points at their own (-DKokkos_ROOT=/path/to/kokkos-4.x for CUDA/HIP).
set(SHEARJAM_DEFAULT_KOKKOS "$ENV{HOME}/.cache/shearjam/kokkos-3.4-openmp")
if(NOT Kokkos_ROOT AND NOT DEFINED ENV{Kokkos_ROOT} AND EXISTS "${SHEARJAM_DEFAULT_KOKKOS}")
  set(Kokkos_ROOT "${SHEARJAM_DEFAULT_KOKKOS}")
endif()
if(Kokkos_ROOT AND NOT KokkosKernels_ROOT)
  set(KokkosKernels_ROOT "${Kokkos_ROOT}")
endif()
cmake_policy(SET CMP0074 NEW) # honour <Pkg>_ROOT

find_package(Kokkos REQUIRED)
message(STATUS "shearjam: Kokkos ${Kokkos_VERSION} from ${Kokkos_DIR}")

find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

# Trajectories and checkpoints (C API only: works with the serial and the MPI builds of HDF5).
find_package(HDF5 REQUIRED COMPONENTS C)
include(${CMAKE_CURRENT_LIST_DIR}/Hdf5Target.cmake) # CMake < 3.19 has no imported target
if(SHEARJAM_ENABLE_MPI)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_FOUND)
    message(STATUS "MPI not found: sweeps run their points in turn")
    set(SHEARJAM_ENABLE_MPI OFF)
  endif()
endif()
if(SHEARJAM_ENABLE_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SHEARJAM_ENABLE_PERF)
  find_package(benchmark QUIET)
  if(NOT benchmark_FOUND)
    message(STATUS "Google Benchmark not found: perf/ disabled")
    set(SHEARJAM_ENABLE_PERF OFF)
  endif()
endif()
# Kokkos Kernels: only the benchmarks use it (perf/AlternativeBenchmarks.cpp,
# perf/KokkosKernelsBenchmarks.cpp), so only they need it.
if(SHEARJAM_ENABLE_PERF)
  find_package(KokkosKernels REQUIRED)
  # Kokkos Kernels 3.x and 4.x export different target spellings.
  foreach(tgt Kokkos::kokkoskernels KokkosKernels::kokkoskernels kokkoskernels)
    if(TARGET ${tgt})
      set(SHEARJAM_KOKKOSKERNELS_TARGET ${tgt})
      break()
    endif()
  endforeach()
  if(NOT SHEARJAM_KOKKOSKERNELS_TARGET)
    message(FATAL_ERROR "KokkosKernels found but it exports no known target")
  endif()
  message(STATUS "shearjam: Kokkos Kernels target ${SHEARJAM_KOKKOSKERNELS_TARGET}")
endif()
