// SPDX-License-Identifier: BSD-3-Clause
#include "run/Restart.hpp"

#include <fmt/format.h>

#include <iostream>
#include <sstream>
#include <vector>

namespace shearjam {
namespace fs = std::filesystem;

void requireSameInput(const Params& params, const std::string& checkpointInput,
                      const std::string& checkpointPath) {
  Params old = parseResolvedInput(checkpointInput, checkpointPath);
  old.run.strain = params.run.strain;  // may change: a restart can extend a run
  old.run.checkpoint_strain = params.run.checkpoint_strain;
  old.run.strain_max = params.run.strain_max;
  // Keys the run never reads may differ (a default that changed since the checkpoint).
  if (old.integrator.method != choice::Method::Rkc)
    old.integrator.stages = params.integrator.stages;
  if (!old.integrator.errorControlled()) old.integrator.tolerance = params.integrator.tolerance;
  std::istringstream a(toToml(old)), b(toToml(params));
  std::string lineA, lineB, section;
  while (std::getline(a, lineA) && std::getline(b, lineB)) {
    if (!lineA.empty() && lineA[0] == '[') section = lineA.substr(1, lineA.find(']') - 1);
    if (lineA == lineB) continue;
    const std::string key = lineB.substr(0, lineB.find(' '));
    throw InputError(fmt::format(
        "--restart {}: {}.{} differs from the checkpoint's run (checkpoint: \"{}\", now: \"{}\"); "
        "a restart may change only run.strain, run.strain_max and run.checkpoint_strain",
        checkpointPath, section, key, lineA, lineB));
  }
}

Params continuedRun(const Params& requested, const Checkpoint& c, const std::string& path) {
  std::vector<std::string> kept;
  const Params p = continuedParams(requested, parseResolvedInput(c.input, path), &kept);
  for (const std::string& k : kept)
    std::cerr << fmt::format("note: {} as the checkpoint's run (today's default differs)\n", k);
  requireSameInput(p, c.input, path);
  return p;
}

fs::path setAside(const fs::path& path) {
  fs::path aside = fs::path(path).replace_extension(".damaged.h5");
  for (int k = 2; fs::exists(aside); ++k)
    aside = fs::path(path).replace_extension(fmt::format(".damaged-{}.h5", k));
  fs::rename(path, aside);
  return aside;
}

}  // namespace shearjam
