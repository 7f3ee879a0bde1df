// SPDX-License-Identifier: BSD-3-Clause
// The checkpoint reader (seeds: valid sealed checkpoints, which the fuzzer flips and cuts): it must
// throw std::runtime_error naming the file, or return a state that configurationOf (what a run
// started from a checkpoint does next) turns into a configuration without reading out of bounds.
#include <Kokkos_Core.hpp>
#include <cstdint>
#include <cstdlib>

#include "FuzzInput.hpp"
#include "io/Checkpoint.hpp"

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  Kokkos::initialize(*argc, *argv);
  std::atexit(Kokkos::finalize);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Only sealed inputs (format 3): an unsealed file (formats 1 and 2, from before the seal) goes
  // to libhdf5 unchecked, and libhdf5 1.10.8 overflows heap buffers on corrupt attribute
  // headers there (found here twice; README: give such files only ones this program wrote).
  // Fuzzing that path finds libhdf5's bugs, not ours; the seal's own checks stay fuzzed.
  static const std::string magic = "shearjam checkpoint seal\n";
  if (size < magic.size() ||
      std::string(reinterpret_cast<const char*>(data), magic.size()) != magic)
    return 0;
  const std::string path = shearjam::fuzz::writeInput("checkpoint.h5", data, size);
  try {
    const shearjam::Checkpoint c = shearjam::readCheckpoint(path);
    shearjam::configurationOf(c.sim);
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).rfind(path, 0) != 0) std::abort();  // must name the file
  }
  return 0;
}
