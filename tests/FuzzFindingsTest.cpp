// SPDX-License-Identifier: BSD-3-Clause
// Inputs the libFuzzer harnesses (fuzz/) or their review found to crash a reader or break its
// contract, each now a clean error or a valid result.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "Shell.hpp"
#include "io/Checkpoint.hpp"
#include "io/Hdf5.hpp"
#include "io/LfdemFile.hpp"
#include "sim/Configuration.hpp"

using namespace shearjam;
namespace fs = std::filesystem;

namespace {
std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = (test::scratchDir("fuzz_findings_" + name) / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

template <class F>
void expectErrorNaming(const std::string& path, F read) {
  try {
    read();
    ADD_FAILURE() << path << " was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

/// A valid checkpoint of one particle (no neighbors) at `name`, for a test to damage.
std::string oneParticleCheckpoint(const std::string& name) {
  Checkpoint c;
  c.sim.radius = {1};
  c.sim.x = {1, 2, 3};
  c.sim.offsets = {0, 0};
  const std::string path = writeFile(name, "");
  writeCheckpoint(path, c);
  return path;
}
}  // namespace

// fuzz_lfdem: "2+0" reads as lx = 2, ly = +0: a box of zero thickness, whose wrap divided by 0
// and placed every particle at NaN.
TEST(FuzzFindings, LfDemBoxOfZeroLengthIsRefused) {
  const std::string path = writeFile("zero_ly.dat",
                                     "# np1 np2 vf lx ly /lz vf1 vf2\n"
                                     "1 1 0.01 2+0 30 10 0.005 0.005\n"
                                     "1 1 1 1\n"
                                     "2 2 2 1.4\n");
  EXPECT_THROW(readLfDemConfiguration(path), InputError);
  expectErrorNaming(path, [&] { readLfDemConfiguration(path); });
}

// Review: a particle count beyond int (UB in the cast) or beyond what the file can hold (an
// allocation of terabytes before the first particle line is read).
TEST(FuzzFindings, LfDemAbsurdParticleCountIsRefusedBeforeAllocating) {
  for (const char* counts : {"1e12 0", "3000000 0", "-5 7", "1.5 1", "nan 1"}) {
    const std::string path =
        writeFile("count.dat", std::string("# np1 np2 vf lx ly lz vf1 vf2\n") + counts +
                                   " 0.1 20 20 20 0.05 0.05\n" + "1 1 1 1\n2 2 2 1\n");
    EXPECT_THROW(readLfDemConfiguration(path), InputError) << counts;
  }
}

// fuzz_lfdem: y = 1.4 in a box Ly = 0.02 wrapped to -2.2e-16, outside [0, Ly): 1.4/0.02 rounds
// up to 70 while 70 × 0.02 > 1.4.
TEST(FuzzFindings, WrapNeverLeavesACoordinateBelowZero) {
  const Box box{12, 0.02, 12, 0};
  const Vec3 r = box.wrap(Vec3{1, 1.4, 1.4 * 600});
  EXPECT_GE(r.y, 0);
  EXPECT_LT(r.y, box.Ly);
  EXPECT_GE(r.z, 0);
  EXPECT_LT(r.z, box.Lz);
  // The same particle read from a file (LF_DEM's z is our y).
  const std::string path = writeFile(
      "wrap.dat", "# np1 np2 vf lx ly lz vf1 vf2\n1 0 0.01 12 12 0.02 0.01 0\n1 5 1.4 0.5\n");
  const Configuration c = readLfDemConfiguration(path);
  auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), c.x);
  EXPECT_GE(x(0, 1), 0);
  EXPECT_LT(x(0, 1), c.box.Ly);
}

// fuzz_lfdem (CI): a coordinate of 8.9e45 in a box of 10 wrapped to a point far outside the box,
// because floor(z / L) * L no longer equals z to within L. Coordinates (and dispx) beyond 1e6 box
// lengths are refused; one 1e5 lengths away still wraps into the box.
TEST(FuzzFindings, LfDemCoordinateTooFarToWrapIsRefused) {
  const std::string header = "# np1 np2 vf lx ly lz vf1 vf2 dispx\n";
  const std::string far =
      writeFile("far.dat", header + "1 1 0.01 20 30 10 0.005 0.005 0\n1 1 1 1\n2 2 " +
                               std::string(45, '8') + "2 1.4\n");
  expectErrorNaming(far, [&] { readLfDemConfiguration(far); });
  const std::string shear =
      writeFile("shear.dat", header + "1 0 0.01 20 30 10 0.01 0 1e30\n1 1 1 1\n");
  expectErrorNaming(shear, [&] { readLfDemConfiguration(shear); });

  const std::string ok =
      writeFile("ok.dat", header + "1 0 0.01 20 30 10 0.01 0 0\n-2000001 3e6 999999.5 1\n");
  const Configuration c = readLfDemConfiguration(ok);
  auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), c.x);
  EXPECT_NEAR(x(0, 0), 19, 1e-9);   // -2000001 mod 20
  EXPECT_NEAR(x(0, 1), 9.5, 1e-9);  // LF_DEM z = 999999.5 mod 10
  EXPECT_NEAR(x(0, 2), 0, 1e-9);    // LF_DEM y = 3e6 mod 30
}

// fuzz_lfdem (session 36): an LF_DEM shift of -7.8e-44 in a box of lx = 10 gave the offset
// -7.8e-44 - 10 floor(-7.8e-45) = 10 exactly, outside [0, Lx). Box::setOffset folds it back.
TEST(FuzzFindings, LfDemTinyNegativeShiftWrapsIntoTheBox) {
  const std::string header = "# np1 np2 vf lx ly lz vf1 vf2 dispx\n";
  const std::string tiny =
      writeFile("tiny.dat", header + "1 0 0.01 10 30 10 0.01 0 -7.8e-44\n1 1 1 1\n");
  const Configuration c = readLfDemConfiguration(tiny);
  EXPECT_GE(c.box.offset, 0);
  EXPECT_LT(c.box.offset, c.box.Lx);
  Box b{10, 10, 10, 0};
  b.shear(-7.8e-45);  // the same through the shear that every step applies
  EXPECT_GE(b.offset, 0);
  EXPECT_LT(b.offset, b.Lx);
}

// Review (the path fuzz_checkpoint drives): a checkpoint whose position holds fewer values than
// 3 per radius made configurationOf read past the end of the array.
TEST(FuzzFindings, CheckpointWithTooFewPositionsIsRefused) {
  Checkpoint c;
  c.sim.radius = {1, 1.4};
  c.sim.x = {1, 2, 3, 4, 5, 6};
  c.sim.offsets = {0, 0, 0};
  const std::string path = writeFile("short.h5", "");
  writeCheckpoint(path, c);
  {
    h5::Handle file = h5::openFile(path, h5::Mode::ReadWrite);
    h5::Handle particles = h5::openGroup(file, "simulation/particles");
    ASSERT_GE(H5Ldelete(particles, "position", H5P_DEFAULT), 0);
    h5::writeArray(particles, "position", std::vector<double>{1, 2, 3}, {1, 3});
  }
  sealCheckpoint(path);  // the inner check, not the seal, must refuse it
  expectErrorNaming(path, [&] { configurationOf(readCheckpoint(path).sim); });
}

// fuzz_checkpoint: a flipped byte in a dataspace made a dataset claim 2^58 values, which
// readArray allocated before HDF5 could say the file holds no such data.
TEST(FuzzFindings, CheckpointDatasetClaimingMoreThanTheFileIsRefused) {
  const std::string path = oneParticleCheckpoint("huge.h5");
  {
    h5::Handle file = h5::openFile(path, h5::Mode::ReadWrite);
    h5::Handle sim = h5::openGroup(file, "simulation/neighbors");
    ASSERT_GE(H5Ldelete(sim, "offsets", H5P_DEFAULT), 0);
    // Chunked and never written: a valid file whose dataset claims 8 TB of fill values.
    const hsize_t dims[1] = {hsize_t(1) << 40}, chunk[1] = {1024};
    h5::Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose, "dataspace");
    h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "properties");
    ASSERT_GE(H5Pset_chunk(dcpl, 1, chunk), 0);
    h5::Handle set(
        H5Dcreate2(sim, "offsets", H5T_NATIVE_INT, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose,
        "dataset");
  }
  sealCheckpoint(path);
  try {
    readCheckpoint(path);
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("can hold"), std::string::npos) << e.what();
  }
}

// fuzz_checkpoint (4 min run): a flipped byte in neighbor_drift's datatype (format 3; format 4's
// /simulation/neighbors/drift_since_build) made it a float of 2 GB per value, and HDF5's type
// conversion allocated 4 GB for its two values. A dataset whose
// stored type is no integer or float of at most 8 bytes is refused, naming it.
TEST(FuzzFindings, CheckpointDatasetOfAnOddTypeIsRefused) {
  const auto replaced = [](const std::string& path, hid_t type) {
    {
      h5::Handle file = h5::openFile(path, h5::Mode::ReadWrite);
      h5::Handle sim = h5::openGroup(file, "simulation/neighbors");
      ASSERT_GE(H5Ldelete(sim, "drift_since_build", H5P_DEFAULT), 0);
      const hsize_t dims[1] = {2};
      h5::Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose, "dataspace");
      h5::Handle set(
          H5Dcreate2(sim, "drift_since_build", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
          H5Dclose, "dataset");
    }
    sealCheckpoint(path);  // the type check, not the seal, must refuse it
  };
  h5::Handle wide(H5Tcopy(H5T_NATIVE_DOUBLE), H5Tclose, "type");
  ASSERT_GE(H5Tset_size(wide, 64), 0);  // a float padded to 64 bytes: valid HDF5, not ours
  const std::string widePath = oneParticleCheckpoint("wide.h5");
  replaced(widePath, wide);
  h5::Handle text(H5Tcopy(H5T_C_S1), H5Tclose, "type");
  ASSERT_GE(H5Tset_size(text, 8), 0);
  const std::string textPath = oneParticleCheckpoint("text.h5");
  replaced(textPath, text);
  for (const std::string& path : {widePath, textPath}) {
    try {
      readCheckpoint(path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("drift_since_build"), std::string::npos) << e.what();
    }
  }
}

// Review: H5Aread fills every value of the attribute, so a "threads" of 1000 values wrote 4000
// bytes into one int on the stack.
TEST(FuzzFindings, CheckpointThreadsAttributeOfManyValuesIsRefused) {
  const std::string path = oneParticleCheckpoint("threads.h5");
  {
    h5::Handle file = h5::openFile(path, h5::Mode::ReadWrite);
    h5::setAttribute(file, "threads", std::vector<int>(1000, 2));
  }
  sealCheckpoint(path);
  expectErrorNaming(path, [&] { readCheckpoint(path); });
}
