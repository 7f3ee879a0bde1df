#pragma once
/// \file Sweep.hpp
/// Sweep files (INTERFACE.md §Sweep file): a base input, overrides for every point, and points
/// as the cartesian product of [vary] lists and/or explicit [[point]] tables.
#include <string>
#include <utility>
#include <vector>

namespace shearjam {

/// A value without its TOML quotes ("inf" → inf), for names and tables.
std::string plainValue(const std::string& tomlValue);

struct SweepPoint {
  std::vector<std::pair<std::string, std::string>> values;  ///< key, value in TOML syntax
  /// The directory name: "key=value,key=value" in the order of the keys (filesystem-safe).
  std::string name() const;
  /// The values as --set assignments.
  std::vector<std::string> overrides() const;
};

struct SweepPlan {
  std::string path;              ///< the sweep file
  std::string base;              ///< the base input (resolved against the sweep file)
  std::vector<std::string> set;  ///< [set]: assignments applied to every point
  /// The keys that vary: those of [vary] (alphabetical: TOML tables keep no order), then new
  /// ones of the [[point]]s.
  std::vector<std::string> keys;
  std::vector<SweepPoint> points;  ///< product of [vary] (last key fastest), then [[point]]s
};

/// Reads and checks a sweep file: every key must be an input key, and every point must make a
/// valid input (InputError naming the file, the point and the key otherwise).
SweepPlan readSweep(const std::string& path);

}  // namespace shearjam
