#include "app/Commands.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "config/Params.hpp"

namespace shearjam {
namespace fs = std::filesystem;

std::string defaultOutputDir(const std::string& input) {
  return (fs::path("runs") / fs::path(input).stem()).string();
}

namespace {
/// Creates DIR and writes the resolved input there (what every later command starts from).
std::string prepareOutput(const RunOptions& o, const Params& p) {
  const std::string dir = o.out.empty() ? defaultOutputDir(o.input) : o.out;
  fs::create_directories(dir);
  std::ofstream(fs::path(dir) / "input.toml") << toToml(p);
  return dir;
}
}  // namespace

int runCommand(const RunOptions& o) {
  const Params p = loadParams(o.input, o.overrides);
  const std::string dir = prepareOutput(o, p);
  std::cout << fmt::format("input {} validated; resolved input written to {}/input.toml\n", o.input,
                           dir)
            << "the simulation engine is not built yet (issue 3): nothing simulated\n";
  return 0;
}

int initCommand(const RunOptions& o) {
  const Params p = loadParams(o.input, o.overrides);
  const std::string dir = prepareOutput(o, p);
  std::cout << fmt::format("resolved input written to {}/input.toml\n", dir)
            << "the configuration generator is not built yet (issue 3)\n";
  return 0;
}

int sweepCommand(const std::string& sweepFile, const std::string&) {
  std::cerr << fmt::format("error: {}: sweeps are not built yet (issue 7)\n", sweepFile);
  return 1;
}

}  // namespace shearjam
