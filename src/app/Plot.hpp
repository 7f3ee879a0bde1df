// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Plot.hpp
/// The pictures a command draws after its results are written: it calls an analysis script
/// (analysis/*.py) with Python. A missing Python or matplotlib never fails the command; it
/// leaves one line saying why no picture was drawn.
#include <string>
#include <vector>

namespace shearjam {

/// Runs analysis/SCRIPT with ARGS under $SHEARJAM_PYTHON (default: Debian's /usr/bin/python3,
/// else python3 on PATH). True when it drew; else one line on stdout says why not (`what`
/// names the picture, e.g. "run.png"): the script's own when it lacks matplotlib (exit 3).
bool drawPicture(const std::string& what, const std::string& script,
                 const std::vector<std::string>& args);

}  // namespace shearjam
