// SPDX-License-Identifier: BSD-3-Clause
#include "io/LfdemBinaryFile.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

namespace shearjam {
namespace {
constexpr std::int32_t kLabelled = -1, kFormat = 2;
constexpr std::size_t kHeaderBytes = 3 * 4 + 6 * 8, kParticleBytes = 4 * 8,
                      kContactBytes = 2 * 4 + 6 * 8;

/// Little-endian reads from the file's bytes, refusing to run past their end.
class Bytes {
 public:
  Bytes(std::vector<char> data, const std::string& path) : data_(std::move(data)), path_(path) {}
  template <class T>
  T next(const char* what) {
    if (at_ + sizeof(T) > data_.size())
      throw InputError(fmt::format("{}: LF_DEM binary configuration cut short at byte {} ({})",
                                   path_, at_, what));
    T v;
    std::memcpy(&v, data_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  Vec3 nextVec3(const char* what) {
    const double x = next<double>(what), y = next<double>(what), z = next<double>(what);
    return Vec3{x, y, z};
  }
  std::size_t size() const { return data_.size(); }
  std::size_t at() const { return at_; }

 private:
  std::vector<char> data_;
  std::string path_;
  std::size_t at_ = 0;
};

/// LF_DEM (x, y vorticity, z gradient) → ours (x, y gradient, z vorticity).
Vec3 swapped(const Vec3& v) {
  return Vec3{v.x, v.z, v.y};
}
}  // namespace

bool isLfDemBinaryConfiguration(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::int32_t first = 0;
  return in.read(reinterpret_cast<char*>(&first), sizeof first) && first == kLabelled;
}

Configuration readLfDemBinaryConfiguration(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the configuration file", path));
  Bytes b(std::vector<char>(std::istreambuf_iterator<char>(in), {}), path);
  if (b.next<std::int32_t>("label") != kLabelled)
    throw InputError(fmt::format("{}: not an LF_DEM binary configuration (no label -1)", path));
  const std::int32_t format = b.next<std::int32_t>("format");
  if (format != kFormat)
    throw InputError(fmt::format(
        "{}: LF_DEM binary configuration format {}: only format 2 (its base configuration with "
        "contact states) is read",
        path, format));
  const std::int32_t np = b.next<std::int32_t>("np");
  if (!(np >= 1) || kHeaderBytes + static_cast<std::size_t>(np) * kParticleBytes > b.size())
    throw InputError(fmt::format(
        "{}: np = {}: expected a particle count in [1, {}] (what the file can hold)", path, np,
        b.size() > kHeaderBytes ? (b.size() - kHeaderBytes) / kParticleBytes : 0));
  b.next<double>("vf");
  const double lx = b.next<double>("lx"), ly = b.next<double>("ly"), lz = b.next<double>("lz");
  const double dispx = b.next<double>("shift x"), dispy = b.next<double>("shift y");
  if (!(lx > 0 && ly > 0 && lz > 0 && std::isfinite(lx) && std::isfinite(ly) && std::isfinite(lz)))
    throw InputError(fmt::format(
        "{}: lx, ly, lz = {} {} {}: expected a 3D box (all finite and > 0)", path, lx, ly, lz));
  if (!(std::isfinite(dispx) && std::fabs(dispx) <= 1e6 * lx) || dispy != 0)
    throw InputError(
        fmt::format("{}: Lees-Edwards shift ({}, {}): expected a finite shift along x alone", path,
                    dispx, dispy));
  Configuration c = allocateConfiguration(np);
  c.box = Box{lx, lz, ly, 0};
  c.box.setOffset(dispx);
  c.strain = dispx / lz;
  auto hx = Kokkos::create_mirror_view(c.x);
  auto ha = Kokkos::create_mirror_view(c.radius);
  for (int i = 0; i < np; ++i) {
    const Vec3 r = b.nextVec3("positions");
    const double a = b.next<double>("radii");
    if (!(a > 0) || !std::isfinite(a) || !std::isfinite(r.x) || !std::isfinite(r.y) ||
        !std::isfinite(r.z) || std::fabs(r.x) > 1e6 * lx || std::fabs(r.y) > 1e6 * ly ||
        std::fabs(r.z) > 1e6 * lz)
      throw InputError(fmt::format(
          "{}: particle {} of {}: position ({}, {}, {}), radius {}: expected finite positions "
          "near the box and a radius > 0",
          path, i + 1, np, r.x, r.y, r.z, a));
    const Vec3 w = c.box.wrap(swapped(r));
    hx(i, 0) = w.x, hx(i, 1) = w.y, hx(i, 2) = w.z;
    ha(i) = a;
  }
  Kokkos::deep_copy(c.x, hx);
  Kokkos::deep_copy(c.radius, ha);
  const std::uint32_t contacts = b.next<std::uint32_t>("contact count");
  if (b.size() - b.at() != static_cast<std::size_t>(contacts) * kContactBytes)
    throw InputError(fmt::format(
        "{}: {} contacts take {} bytes, the file has {} after the particles", path, contacts,
        static_cast<std::size_t>(contacts) * kContactBytes, b.size() - b.at()));
  c.springs.reserve(contacts);
  for (std::uint32_t k = 0; k < contacts; ++k) {
    ContactSeed s;
    s.i = static_cast<int>(b.next<std::uint32_t>("contact p0"));
    s.j = static_cast<int>(b.next<std::uint32_t>("contact p1"));
    if (!(s.i >= 0 && s.i < s.j && s.j < np))
      throw InputError(fmt::format("{}: contact {} of {}: pair ({}, {}): expected p0 < p1 < {}",
                                   path, k + 1, contacts, s.i, s.j, np));
    s.xi = swapped(b.nextVec3("sliding stretch"));
    s.psi = swapped(b.nextVec3("rolling stretch")) * -1.0;
    for (double v : {s.xi.x, s.xi.y, s.xi.z, s.psi.x, s.psi.y, s.psi.z})
      if (!(std::fabs(v) < lx))
        throw InputError(fmt::format(
            "{}: contact {} of {} ({}, {}): a spring stretch of {}: expected finite and shorter "
            "than the box",
            path, k + 1, contacts, s.i, s.j, v));
    c.springs.push_back(s);
  }
  return c;
}

}  // namespace shearjam
