// SPDX-License-Identifier: BSD-3-Clause
#include "io/EvaluationFiles.hpp"

#include <fmt/format.h>

#include "io/TextFile.hpp"

namespace shearjam {
namespace {
std::string tensorJson(const Sym3& s) {
  return fmt::format(
      "{{\"xx\": {:.17g}, \"yy\": {:.17g}, \"zz\": {:.17g}, \"xy\": {:.17g}, \"xz\": {:.17g}, "
      "\"yz\": {:.17g}}}",
      s.xx, s.yy, s.zz, s.xy, s.xz, s.yz);
}
}  // namespace

std::filesystem::path writeEvaluation(const std::filesystem::path& dir, const Evaluation& e) {
  std::string csv = "particle,radius,x,y,z,U_x,U_y,U_z,Omega_x,Omega_y,Omega_z\n";
  for (std::size_t i = 0; i < e.radius.size(); ++i) {
    csv += fmt::format("{},{:.17g}", i, e.radius[i]);
    for (int c = 0; c < 3; ++c) csv += fmt::format(",{:.17g}", e.position[3 * i + c]);
    for (int c = 0; c < 6; ++c) csv += fmt::format(",{:.17g}", e.velocity[6 * i + c]);
    csv += '\n';
  }
  const Sym3 total = e.stress.total();
  std::string parts;  // "hydro": [...], ..., "total": [...]
  for (int p = 0; p < kStressParts; ++p)
    parts += fmt::format("\"{}\": {}, ", kStressPartNames[p], tensorJson(e.stress.part[p]));
  parts += fmt::format("\"total\": {}", tensorJson(total));
  const std::string json = fmt::format(
      "{{\n  \"N\": {},\n  \"shear_rate\": {:.17g},\n  \"eta_r\": {:.17g},\n"
      "  \"N1\": {:.17g},\n  \"N2\": {:.17g},\n  \"cg_iterations\": {},\n"
      "  \"stress\": {{{}}},\n"
      "  \"units\": \"velocities U - U_inf, Omega - Omega_inf in the run's units (a gammadot for "
      "F0 = 0, else F0/(6 pi eta0 a)); particle stress in eta0 gammadot (F0 = 0) or sigma0; N1 = "
      "xx - yy, N2 = yy - zz of the particle stress\",\n  \"input\": {}\n}}\n",
      e.radius.size(), e.rate, e.etaR, total.xx - total.yy, total.yy - total.zz, e.cgIterations,
      parts, e.inputJson);
  writeFileAtomically(dir / "evaluation.json", json);
  writeFileAtomically(dir / "evaluation.csv", csv);
  return dir / "evaluation.csv";
}

}  // namespace shearjam
