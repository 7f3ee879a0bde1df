# SPDX-License-Identifier: BSD-3-Clause
# libFuzzer harnesses, one per input a user hands us (configure with clang and
# -DSHEARJAM_FUZZ=ON; scripts/check-sanitizers.sh does, in build-fuzz/). Every target of that build
# is compiled with -fsanitize=fuzzer-no-link,address,undefined (CMAKE_CXX_FLAGS); the harnesses
# link libFuzzer's main. Each input must end in a valid result or a documented exception.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SHEARJAM_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

# The readers that need Kokkos or HDF5, without the rest of shearjam_core (the engine).
add_library(shearjam_fuzz_readers STATIC ../src/sim/Configuration.cpp ../src/io/LfdemFile.cpp
                                         ../src/io/LfdemBinaryFile.cpp
                                         ../src/io/Checkpoint.cpp
                                         ../src/io/CheckpointLegacy.cpp
                                         ../src/io/Hdf5.cpp)
target_link_libraries(shearjam_fuzz_readers PUBLIC shearjam_kernels shearjam_config fmt::fmt
                                                   HDF5::HDF5)

foreach(harness Params Sweep LfDem Checkpoint)
  string(TOLOWER ${harness} name)
  add_executable(fuzz_${name} Fuzz${harness}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE shearjam_fuzz_readers)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
