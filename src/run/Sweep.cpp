// SPDX-License-Identifier: BSD-3-Clause
#include "run/Sweep.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "io/Checkpoint.hpp"
#include "io/TextFile.hpp"
#include "run/Run.hpp"
#include "sim/Simulation.hpp"

namespace shearjam {
namespace fs = std::filesystem;

namespace {

/// A finished point to go on with: not steady, not jammed, and short of run.strain_max.
bool toExtend(const Params& params, const fs::path& point) {
  if (params.run.strain_max <= params.run.strain || !fs::exists(point / "checkpoint.h5"))
    return false;
  std::string steady, jammed;
  for (const auto& [key, value] : summaryFields((point / "summary.json").string())) {
    if (key == "steady") steady = value;
    if (key == "jammed") jammed = value;
  }
  if (steady != "0" || jammed == "1") return false;
  try {
    const Checkpoint c = readCheckpoint((point / "checkpoint.h5").string());
    return c.sim.strain <
           c.run.startStrain + params.run.strain_max - 0.01 * params.run.checkpoint_strain;
  } catch (const std::exception& e) {
    // A finished point stays as it is; only its extension is given up (the sweep goes on).
    std::cerr << fmt::format("warning: not extended: {}\n", e.what());
    return false;
  }
}

}  // namespace

PointStatus runPoint(const Params& params, const std::string& dir, bool force,
                     const std::string& label) {
  const fs::path point(dir);
  if (fs::exists(point / "summary.json") && !force) {
    if (!toExtend(params, point)) {
      std::cerr << fmt::format("{} {}: finished, kept\n", label, dir);
      return PointStatus::Kept;
    }
    std::cerr << fmt::format("{} {}: not steady, going on towards run.strain_max = {:g}\n", label,
                             dir, params.run.strain_max);
  }
  if (fs::exists(point / "error.txt") && !force) {
    std::cerr << fmt::format("{} {}: failed earlier (see error.txt; --force reruns it)\n", label,
                             dir);
    return PointStatus::Failed;
  }
  const bool resume = fs::exists(point / "checkpoint.h5") && !force;
  try {
    if (resume) {
      std::cerr << fmt::format("{} {}: resuming\n", label, dir);
      runSimulation(params, dir, (point / "checkpoint.h5").string());
      return PointStatus::Resumed;
    }
    std::cerr << fmt::format("{} {}\n", label, dir);
    fs::create_directories(point);
    removeRunOutputs(dir);
    runSimulation(params, dir);
    return PointStatus::Ran;
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& e) {
    // SimulationError has already written error.txt; anything else (a bad checkpoint, a full
    // disk) is written here. The other points go on.
    if (!fs::exists(point / "error.txt")) std::ofstream(point / "error.txt") << e.what() << '\n';
    std::cerr << fmt::format("{} {}: failed: {}\n", label, dir, e.what());
    return PointStatus::Failed;
  }
}

std::vector<std::pair<std::string, std::string>> summaryFields(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read", path));
  std::vector<std::pair<std::string, std::string>> out;
  // Our summary.json has one top-level field per line: "  \"key\": value,".
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("  \"", 0) != 0) continue;
    const auto close = line.find("\": ", 3);
    if (close == std::string::npos) continue;
    const std::string key = line.substr(3, close - 3);
    std::string value = line.substr(close + 3);
    if (!value.empty() && value.back() == ',') value.pop_back();
    if (value == "true" || value == "false") value = value == "true" ? "1" : "0";
    if (value.empty() || value[0] == '"' || value[0] == '[' || value[0] == '{') continue;
    out.emplace_back(key, value);
  }
  return out;
}

std::string writeSweepTable(const SweepPlan& plan, const std::string& dir) {
  std::vector<std::string> columns;
  std::vector<std::vector<std::pair<std::string, std::string>>> fields(plan.points.size());
  std::vector<std::string> status(plan.points.size(), "missing");
  for (size_t k = 0; k < plan.points.size(); ++k) {
    const fs::path point = fs::path(dir) / plan.points[k].name();
    if (fs::exists(point / "summary.json")) {
      fields[k] = summaryFields((point / "summary.json").string());
      status[k] = "finished";
      for (const auto& [key, value] : fields[k]) {
        if (key == "jammed" && value == "1") status[k] = "jammed";
        if (key == "wall_seconds") continue;
        if (std::find(columns.begin(), columns.end(), key) == columns.end()) columns.push_back(key);
      }
    } else if (fs::exists(point / "error.txt")) {
      status[k] = "failed";
    }
  }
  std::string t = "point";
  for (const auto& key : plan.keys) t += "," + key;
  t += ",status";
  for (const auto& c : columns) t += "," + c;
  t += "\n";
  for (size_t k = 0; k < plan.points.size(); ++k) {
    const SweepPoint& p = plan.points[k];
    t += "\"" + p.name() + "\"";  // quoted: names hold commas
    for (const auto& key : plan.keys) {
      std::string v;
      for (const auto& [pk, pv] : p.values)
        if (pk == key) v = pv;
      t += "," + plainValue(v);
    }
    t += "," + status[k];
    for (const auto& c : columns) {
      std::string v;
      for (const auto& [key, value] : fields[k])
        if (key == c) v = value;
      t += "," + v;
    }
    t += "\n";
  }
  const fs::path csv = fs::path(dir) / "sweep.csv";
  writeFileAtomically(csv, t);
  return csv.string();
}

}  // namespace shearjam
