// SPDX-License-Identifier: BSD-3-Clause
#include "app/Plot.hpp"

#include <fmt/format.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace shearjam {
namespace fs = std::filesystem;

namespace {
/// The analysis scripts: $SHEARJAM_ANALYSIS_DIR, else those installed with this binary
/// (<prefix>/bin/shearjam -> <prefix>/share/shearjam/analysis), else the source tree's.
fs::path analysisDir() {
  if (const char* env = std::getenv("SHEARJAM_ANALYSIS_DIR")) return env;
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  const fs::path installed = exe.parent_path().parent_path() / SHEARJAM_ANALYSIS_INSTALL_DIR;
  if (!error && fs::exists(installed / "plot_flowcurve.py")) return installed;
  return SHEARJAM_ANALYSIS_DIR;
}

/// Debian's python3 has matplotlib from apt; a pyenv python3 first on PATH usually has not.
std::string python() {
  if (const char* env = std::getenv("SHEARJAM_PYTHON"); env && *env) return env;
  return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

constexpr int kNoMatplotlib = 3;  // the scripts' exit status when matplotlib is missing
constexpr int kNotFound = 127;    // the shell's, when the interpreter is not there
}  // namespace

bool drawPicture(const std::string& what, const std::string& script,
                 const std::vector<std::string>& args) {
  const std::string py = python();
  std::string command = quoted(py) + " " + quoted((analysisDir() / script).string());
  for (const std::string& a : args) command += " " + quoted(a);
  std::cout.flush();  // our lines before the script's
  const int raw = std::system(command.c_str());
  const int status = raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  if (status == 0) return true;
  if (status == kNotFound)
    std::cout << fmt::format(
        "no {}: no python at {} (set SHEARJAM_PYTHON to a python3 with matplotlib)\n", what, py);
  else if (status != kNoMatplotlib)  // that one the script has said itself
    std::cout << fmt::format("no {}: the plot failed (exit {}); run it yourself: {}\n", what,
                             status, command);
  return false;
}

}  // namespace shearjam
