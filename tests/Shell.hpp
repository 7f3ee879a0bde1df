// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Test helpers around files and the binary: runs shearjam (SHEARJAM_BINARY) with arguments and
// returns exit status and output; reads files whole.
// Scratch directories are per process, so concurrent ctest jobs never share one.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace shearjam::test {

struct Outcome {
  int status;
  std::string output;  ///< stdout and stderr together
};

/// The whole content of a file ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The rows of a run's series.csv (without its header), each as its numbers.
inline std::vector<std::vector<double>> seriesRows(const std::filesystem::path& series) {
  std::istringstream text(slurp(series));
  std::vector<std::vector<double>> rows;
  for (std::string row; std::getline(text, row);) {
    if (row.empty() || !std::isdigit(static_cast<unsigned char>(row[0]))) continue;
    std::vector<double> cells;
    std::istringstream cols(row);
    for (std::string c; std::getline(cols, c, ',');) cells.push_back(std::stod(c));
    rows.push_back(cells);
  }
  return rows;
}

/// The strain column (the first) of a run's series.csv, one entry per row.
inline std::vector<double> seriesStrains(const std::filesystem::path& series) {
  std::vector<double> strains;
  for (const auto& row : seriesRows(series)) strains.push_back(row[0]);
  return strains;
}

/// A fresh, empty temporary directory unique to this process.
inline std::filesystem::path scratchDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("shearjam_" + name + "." + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Runs a /bin/sh command line.
inline Outcome sh(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  std::array<char, 256> buf{};
  while (fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  const int raw = pclose(pipe.release());
  return {WEXITSTATUS(raw), out};
}

/// Runs shearjam with these arguments.
inline Outcome shell(const std::string& args) {
  return sh(std::string(SHEARJAM_BINARY) + " " + args);
}

}  // namespace shearjam::test
