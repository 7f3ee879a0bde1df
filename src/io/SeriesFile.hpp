// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file SeriesFile.hpp
/// A run's series.csv: one row per output interval, its columns named in one place. Every row
/// is flushed and the file's length on disk kept, so a restart can drop what was written after
/// its checkpoint and go on without gaps or duplicates.
#include <filesystem>
#include <fstream>
#include <string>

#include "sim/StepInfo.hpp"

namespace shearjam {

/// An output interval's means, in the run's units.
struct SeriesRow {
  double strain = 0, time = 0, shearRate = 0, etaR = 0, N1 = 0, N2 = 0, pressure = 0, Z = 0;
  double contactsPerParticle = 0, frictionalFraction = 0, stickingFraction = 0;
  double rollingCappedFraction = 0, maxOverlap = 0, dt = 0, cgIterations = 0, kn = 0;
  StressReport stress;  ///< by part
};

class SeriesFile {
 public:
  /// A new file holding the header alone (an old one is replaced).
  static SeriesFile create(const std::filesystem::path& path);
  /// The file cut back to `bytes` (its length at `checkpoint`), to append to.
  static SeriesFile resume(const std::filesystem::path& path, long bytes,
                           const std::string& checkpoint);

  void write(const SeriesRow& row);
  /// The length on disk after the last row.
  long bytes() const { return bytes_; }

 private:
  SeriesFile(const std::filesystem::path& path, std::ios::openmode mode);
  void flush();

  std::filesystem::path path_;
  std::ofstream out_;
  long bytes_ = 0;
};

/// The six components xx,yy,zz,xy,xz,yz, comma-separated, to 10 digits.
std::string csvComponents(const Sym3& s);

}  // namespace shearjam
