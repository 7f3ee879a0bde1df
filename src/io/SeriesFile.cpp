// SPDX-License-Identifier: BSD-3-Clause
#include "io/SeriesFile.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace shearjam {
namespace fs = std::filesystem;
namespace {
std::string header() {
  std::string h =
      "strain,time,shear_rate,eta_r,N1,N2,pressure,Z,contacts_per_particle,"
      "frictional_fraction,sticking_fraction,rolling_capped_fraction,max_overlap,dt,"
      "cg_iterations,kn";
  for (const char* part : kStressPartNames)  // hydro_xx, ..., contact_yz
    for (const char* c : kSym3Components) h += fmt::format(",{}_{}", part, c);
  return h + '\n';
}
}  // namespace

std::string csvComponents(const Sym3& s) {
  return fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}", s.xx, s.yy, s.zz, s.xy,
                     s.xz, s.yz);
}

SeriesFile::SeriesFile(const fs::path& path, std::ios::openmode mode)
    : path_(path), out_(path, mode) {}

SeriesFile SeriesFile::create(const fs::path& path) {
  SeriesFile f(path, std::ios::trunc);
  f.out_ << header();
  f.flush();
  return f;
}

SeriesFile SeriesFile::resume(const fs::path& path, long bytes, const std::string& checkpoint) {
  if (!fs::exists(path) || static_cast<long>(fs::file_size(path)) < bytes)
    throw std::runtime_error(
        fmt::format("{}: missing or shorter than at the checkpoint {}", path.string(), checkpoint));
  fs::resize_file(path, static_cast<uintmax_t>(bytes));
  SeriesFile f(path, std::ios::app);
  if (!f.out_) throw std::runtime_error(fmt::format("{}: cannot write", path.string()));
  f.bytes_ = bytes;
  return f;
}

void SeriesFile::write(const SeriesRow& r) {
  out_ << fmt::format(
      "{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.6g},{:.6g},{:.6g},{:.6g},"
      "{:.6g},{:.6g},{:.4g},{:.6g},{:.6g},",
      r.strain, r.time, r.shearRate, r.etaR, r.N1, r.N2, r.pressure, r.Z, r.contactsPerParticle,
      r.frictionalFraction, r.stickingFraction, r.rollingCappedFraction, r.maxOverlap, r.dt,
      r.cgIterations, r.kn);
  for (int p = 0; p < kStressParts; ++p)
    out_ << (p > 0 ? "," : "") << csvComponents(r.stress.part[p]);
  out_ << '\n';
  flush();
}

void SeriesFile::flush() {
  out_.flush();
  if (!out_) throw std::runtime_error(fmt::format("{}: cannot write", path_.string()));
  bytes_ = static_cast<long>(fs::file_size(path_));  // the length on disk
}

}  // namespace shearjam
