# SPDX-License-Identifier: BSD-3-Clause
# The host side: parameters, simulation loop, I/O, sweeps. Owns the Views, calls kernels/.
# Layers, includes pointing down only (ctest `layering`): app -> run -> io -> sim -> config.
# Input parsing needs no Kokkos: its own library, so toml++ never meets nvcc (Debian's toml++ 3.3
# does not compile under nvcc 11.8) when Kokkos is a CUDA build.
add_library(shearjam_config STATIC config/Params.cpp config/KeyTable.cpp config/Sweep.cpp)
target_include_directories(shearjam_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${SHEARJAM_INCLUDEDIR}>)
target_link_libraries(shearjam_config PUBLIC tomlplusplus::tomlplusplus fmt::fmt)
target_compile_options(shearjam_config PRIVATE -Wall -Wextra -Wshadow)

add_library(shearjam_core STATIC
  app/Commands.cpp
  app/Plot.cpp
  sim/Version.cpp
  sim/Configuration.cpp
  sim/MemoryGuard.cpp
  sim/ImposedStress.cpp
  sim/Simulation.cpp
  sim/SimulationStep.cpp
  sim/SimulationState.cpp
  sim/Chebyshev.cpp
  sim/Integrator.cpp
  sim/RungeKuttaChebyshev.cpp
  sim/StepController.cpp
  sim/StiffnessAdapter.cpp
  sim/WarmStart.cpp
  sim/RedoDiagnosis.cpp
  sim/Statistics.cpp
  sim/SteadyState.cpp
  run/CorrelationSampling.cpp
  run/Restart.cpp
  run/Run.cpp
  run/Summary.cpp
  run/FlowCurve.cpp
  run/Sweep.cpp
  run/Evaluate.cpp
  sim/Correlation.cpp
  sim/Tiling.cpp
  app/Scheduler.cpp
  io/Hdf5.cpp
  io/Checkpoint.cpp
  io/CheckpointLegacy.cpp
  io/Trajectory.cpp
  io/TextFile.cpp
  io/CorrelationTable.cpp
  io/EvaluationFiles.cpp
  io/SeriesFile.cpp
  io/LfdemBinaryFile.cpp
  io/LfdemFile.cpp
)
target_include_directories(shearjam_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${SHEARJAM_INCLUDEDIR}>)
target_link_libraries(shearjam_core PUBLIC shearjam_kernels shearjam_config fmt::fmt HDF5::HDF5)
target_compile_definitions(shearjam_core PRIVATE SHEARJAM_VERSION="${PROJECT_VERSION}"
  SHEARJAM_ANALYSIS_DIR="${PROJECT_SOURCE_DIR}/analysis"
  SHEARJAM_ANALYSIS_INSTALL_DIR="${SHEARJAM_ANALYSIS_INSTALL_DIR}")
if(SHEARJAM_ENABLE_MPI)
  target_link_libraries(shearjam_core PUBLIC MPI::MPI_CXX)
  target_compile_definitions(shearjam_core PUBLIC SHEARJAM_HAVE_MPI)
endif()

add_executable(shearjam app/main.cpp)
target_link_libraries(shearjam PRIVATE shearjam_core CLI11::CLI11)
set_target_properties(shearjam PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
