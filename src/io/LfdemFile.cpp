// SPDX-License-Identifier: BSD-3-Clause
#include "io/LfdemFile.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "io/LfdemBinaryFile.hpp"

namespace shearjam {
namespace {
constexpr double kFourPiOver3 = 4.18879020478639098;

/// The whitespace-separated fields of an LF_DEM header or values line, without its leading '#'
/// (a token of its own, "# np1 ...", or a prefix, "#np1 ...").
std::vector<std::string> lfDemFields(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> fields;
  for (std::string w; in >> w;) fields.push_back(w);
  if (!fields.empty() && fields[0][0] == '#') {
    fields[0].erase(0, 1);
    if (fields[0].empty()) fields.erase(fields.begin());
  }
  return fields;
}
}  // namespace

Configuration readLfDemConfiguration(const std::string& path) {
  if (isLfDemBinaryConfiguration(path)) return readLfDemBinaryConfiguration(path);
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the configuration file", path));
  std::string header, values;
  std::getline(in, header);
  std::getline(in, values);
  const std::vector<std::string> names = lfDemFields(header), fields = lfDemFields(values);
  const auto column = [&](std::initializer_list<const char*> aliases) {
    for (const char* alias : aliases) {
      const auto it = std::find(names.begin(), names.end(), alias);
      if (it != names.end()) return static_cast<int>(it - names.begin());
    }
    return -1;
  };
  const char* required[] = {"np1", "np2", "vf", "lx", "ly", "lz", "vf1", "vf2"};
  const bool known = header.rfind('#', 0) == 0 &&
                     std::all_of(std::begin(required), std::end(required),
                                 [&](const char* name) { return column({name}) >= 0; });
  if (!known)
    throw InputError(fmt::format(
        "{}: not an LF_DEM configuration (expected a header '# np1 np2 vf lx ly lz vf1 vf2 dispx "
        "dispy' or '# np1 np2 vf lx ly lz vf1 vf2 disp')",
        path));
  // LF_DEM pairs the two lines field by field (its values line may start with '#' too).
  if (fields.size() != names.size())
    throw InputError(fmt::format("{}:2: {} values for the {} header fields of line 1", path,
                                 fields.size(), names.size()));
  std::vector<double> number(fields.size());
  for (std::size_t k = 0; k < fields.size(); ++k) {
    std::size_t used = 0;
    try {
      number[k] = std::stod(fields[k], &used);
    } catch (const std::exception&) {
    }
    if (used != fields[k].size() || !std::isfinite(number[k]))
      throw InputError(fmt::format("{}:2: {} = '{}' is not a number", path, names[k], fields[k]));
  }
  const auto value = [&](std::initializer_list<const char*> aliases) {
    const int k = column(aliases);
    return k >= 0 ? number[k] : 0.0;
  };
  const double np1 = value({"np1"}), np2 = value({"np2"}), lx = value({"lx"}), ly = value({"ly"}),
               lz = value({"lz"}), dispx = value({"dispx", "disp"});
  // Each particle takes a line of at least 8 bytes ("0 0 0 1\n"): a larger count is refused
  // before it is allocated.
  const double most = static_cast<double>(std::filesystem::file_size(path)) / 8;
  if (!(np1 >= 0 && np2 >= 0 && np1 + np2 >= 1 && np1 == std::floor(np1) &&
        np2 == std::floor(np2) && np1 + np2 <= most))
    throw InputError(fmt::format(
        "{}:2: np1 = {}, np2 = {}: expected particle counts (integers >= 0, at least one, together "
        "at most {:.0f}, the lines this file can hold)",
        path, np1, np2, std::floor(most)));
  if (!(lx > 0 && ly > 0 && lz > 0))
    throw InputError(
        fmt::format("{}:2: lx, ly, lz = {} {} {}: expected a 3D box (all > 0)", path, lx, ly, lz));
  // Wrapping a coordinate n box lengths away loses n * 1e-16 L: beyond kFarthest lengths the
  // position is noise (and wrap's result can leave the box), so such a file is refused.
  constexpr double kFarthest = 1e6;
  const auto near = [](double v, double L) { return std::abs(v) <= kFarthest * L; };
  if (!near(dispx, lx))
    throw InputError(fmt::format(
        "{}:2: dispx = {}: expected a shear displacement within {:g} box lengths (|dispx| <= {:g})",
        path, dispx, kFarthest, kFarthest * lx));
  const int N = static_cast<int>(np1 + np2);
  Configuration c = allocateConfiguration(N);
  c.box = Box{lx, lz, ly, 0};  // LF_DEM (flow x, vorticity y, gradient z) → ours (x, y=z, z=y)
  c.box.setOffset(dispx);
  c.strain = dispx / lz;
  auto hx = Kokkos::create_mirror_view(c.x);
  auto ha = Kokkos::create_mirror_view(c.radius);
  for (int i = 0; i < N; ++i) {
    double px, py, pz, a;
    if (!(in >> px >> py >> pz >> a) || !(a > 0))
      throw InputError(
          fmt::format("{}: particle {} of {}: expected 'x y z radius'", path, i + 1, N));
    if (!(near(px, lx) && near(py, ly) && near(pz, lz)))
      throw InputError(fmt::format(
          "{}: particle {} of {}: position {} {} {} is more than {:g} box lengths from the box",
          path, i + 1, N, px, py, pz, kFarthest));
    const Vec3 r = c.box.wrap(Vec3{px, pz, py});
    hx(i, 0) = r.x, hx(i, 1) = r.y, hx(i, 2) = r.z;
    ha(i) = a;
  }
  Kokkos::deep_copy(c.x, hx);
  Kokkos::deep_copy(c.radius, ha);
  return c;
}

void writeLfDemConfiguration(const std::string& path, const Configuration& c) {
  auto hx = Kokkos::create_mirror_view_and_copy(HostSpace(), c.x);
  auto ha = Kokkos::create_mirror_view_and_copy(HostSpace(), c.radius);
  const int N = static_cast<int>(ha.extent(0));
  int n1 = 0;
  double v1 = 0, v2 = 0;
  for (int i = 0; i < N; ++i) {
    const double v = kFourPiOver3 * ha(i) * ha(i) * ha(i);
    (ha(i) == ha(0) ? v1 : v2) += v;
    n1 += ha(i) == ha(0) ? 1 : 0;
  }
  const double V = c.box.volume();
  std::ofstream out(path);
  // LF_DEM's reader drops the first token of both lines, so the values line starts with '#' too.
  out << "# np1 np2 vf lx ly lz vf1 vf2 dispx dispy\n";
  // Ours (x, y gradient, z) → LF_DEM (x, y vorticity, z gradient).
  out << fmt::format("# {} {} {:.10g} {:.17g} {:.17g} {:.17g} {:.10g} {:.10g} {:.17g} 0\n", n1,
                     N - n1, (v1 + v2) / V, c.box.Lx, c.box.Lz, c.box.Ly, v1 / V, v2 / V,
                     c.box.offset);
  for (int i = 0; i < N; ++i)
    out << fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}\n", hx(i, 0), hx(i, 2), hx(i, 1), ha(i));
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write the configuration", path));
}

}  // namespace shearjam
