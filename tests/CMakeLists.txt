# SPDX-License-Identifier: BSD-3-Clause
# One test file per module; every test runs on the default execution space with 1 and 2 threads.
include(GoogleTest)

add_executable(shearjam_tests
  TestMain.cpp
  ParamsTest.cpp
  CompatTest.cpp
  NeighborListTest.cpp
  LubricationTest.cpp
  StressletTest.cpp
  ResistanceOperatorTest.cpp
  PreconditionerTest.cpp
  ContactTest.cpp
  ConventionsTest.cpp
  LfdemReferenceTest.cpp
  LfdemBinaryFileTest.cpp
  RegressionHashTest.cpp
  StressControlTest.cpp
  FlowCurveTest.cpp
  PictureTest.cpp
  SimulationTest.cpp
  SolverToleranceTest.cpp
  StepControlTest.cpp
  StiffnessAdapterTest.cpp
  WarmStartTest.cpp
  RedoDiagnosisTest.cpp
  ChebyshevTest.cpp
  StatisticsTest.cpp
  SteadyStateTest.cpp
  CheckpointTest.cpp
  MemoryGuardTest.cpp
  TrajectoryTest.cpp
  SweepTest.cpp
  CorrelationTest.cpp
  TilingTest.cpp
  FuzzFindingsTest.cpp
)
target_link_libraries(shearjam_tests PRIVATE shearjam_core GTest::gtest)
# RegressionHashTest: the bits of a run depend on these too (one word: nvcc_wrapper takes no
# spaces or quotes inside a definition).
string(MAKE_C_IDENTIFIER "${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} native ${SHEARJAM_NATIVE}"
       shearjam_build_flags)
target_compile_definitions(shearjam_tests PRIVATE
  SHEARJAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SHEARJAM_BINARY="$<TARGET_FILE:shearjam>"
  SHEARJAM_BUILD_FLAGS="${shearjam_build_flags}")
add_dependencies(shearjam_tests shearjam)

foreach(threads 1 2)
  gtest_discover_tests(shearjam_tests
    TEST_SUFFIX ".threads${threads}"
    # PROCESSORS: ctest -j never oversubscribes the cores (spinning OpenMP threads would crawl).
    # (One ENVIRONMENT entry only: a ';' here would split the property list and drop PROCESSORS;
    # TestMain sets OMP_PROC_BIND=false itself.)
    PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=${threads}" PROCESSORS ${threads}
    DISCOVERY_TIMEOUT 60
    DISCOVERY_MODE PRE_TEST)  # list tests at ctest time: a GPU build cannot start Kokkos here
endforeach()

# The analysis scripts' own tests (Debian's python3 with numpy).
if(EXISTS /usr/bin/python3)
  add_test(NAME analysis.phij COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_phij.py)
  add_test(NAME analysis.figures
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_figures.py)
  add_test(NAME analysis.paired
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_paired.py)
  add_test(NAME analysis.plots
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_plots.py)
  add_test(NAME analysis.correlation
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_correlation.py)
  # They import the scripts and the package as a user would: with analysis/ on the path.
  set_tests_properties(analysis.phij analysis.figures analysis.paired analysis.plots
    analysis.correlation
    PROPERTIES ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/analysis")
endif()

# Includes point down the layer plan only (app -> run -> io -> sim -> config, kernels below):
# cmake/CheckLayers.cmake names every offending file and line. Its own test runs it on a fixture
# tree with one violation of each kind and expects all six named.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                               -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayers.cmake)
add_test(NAME layering.catches_upward_includes COMMAND ${CMAKE_COMMAND}
         -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layering -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayers.cmake)
set_tests_properties(layering.catches_upward_includes PROPERTIES
  PASS_REGULAR_EXPRESSION "src/io/Upward.hpp:10: #include \"run/Run.hpp\" reaches run.*physics/Pair.hpp\" reaches physics.*layering: 6 violation")

# docs/inputs.md is the key table as `shearjam --help` prints it: no key goes undocumented.
add_test(NAME inputs_reference COMMAND ${CMAKE_COMMAND} -DSHEARJAM=$<TARGET_FILE:shearjam>
         -DDOC=${PROJECT_SOURCE_DIR}/docs/inputs.md -P ${PROJECT_SOURCE_DIR}/cmake/InputsReference.cmake)

# The installed package: cmake --install into a fresh prefix, then a project outside this tree
# finds it, compiles against its headers and links its libraries.
add_test(NAME install.consumer COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
  -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER} -DCC=${CMAKE_C_COMPILER}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/InstallAndBuild.cmake)
set_tests_properties(install.consumer PROPERTIES TIMEOUT 900)
