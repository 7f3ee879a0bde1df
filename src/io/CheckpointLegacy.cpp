// SPDX-License-Identifier: BSD-3-Clause
// Checkpoints of formats 1 to 3: each component's variables packed into unnamed arrays
// ("clock" = strain, time, rate, last |Δγ̇|), told apart by their lengths. Read, never written.
#include "io/CheckpointLegacy.hpp"

#include <fmt/format.h>

#include <cmath>

namespace shearjam {
namespace {

Interval readInterval(const CheckedGroup& loc, const std::string& name) {
  const std::vector<double> d = loc.read<double>(name + "_sums");
  const std::vector<long> c = loc.read<long>(name + "_counts");
  // A checkpoint written before a stress part was added (new pair terms come last) holds fewer
  // parts: its run had none of the later ones, whose sums start at zero.
  const std::size_t parts = d.size() >= 9 ? (d.size() - 3) / 6 : 0;
  if (parts < 1 || d.size() != 3 + 6 * parts || parts > kStressParts || c.size() != 2)
    throw std::runtime_error(fmt::format("{}: malformed running sums", name));
  Interval v;
  v.time = d[0], v.strain = d[1], v.maxOverlap = d[2];
  for (int p = 0; p < static_cast<int>(parts); ++p) {
    const double* s = d.data() + 3 + 6 * p;
    v.part[p] = Sym3{s[0], s[1], s[2], s[3], s[4], s[5]};
  }
  v.steps = c[0], v.cgIterations = c[1];
  return v;
}

}  // namespace

void readLegacyCheckpoint(const CheckedGroup& root, Checkpoint& c) {
  SimulationState& s = c.sim;
  const CheckedGroup sim = root.open("simulation");
  s.x = sim.read<double>("position");
  s.radius = sim.read<double>("radius");
  const auto box = sim.read<double>("box");
  const auto clock = sim.read<double>("clock");
  const auto stiff = sim.read<double>("stiffness_control");
  const auto drift = sim.read<double>("neighbor_drift");
  if (box.size() != 4 || (clock.size() != 3 && clock.size() != 4) || stiff.size() != 3 ||
      drift.size() != 2)
    throw std::runtime_error("malformed simulation scalars");
  s.box.Lx = box[0], s.box.Ly = box[1], s.box.Lz = box[2], s.box.offset = box[3];
  s.strain = clock[0], s.time = clock[1], s.rate = clock[2];
  s.rateChange = clock.size() == 4 ? clock[3] : -1;  // older checkpoints: no last change
  s.steps = sim.readScalar<long>("steps");
  // Older checkpoints did not count them: the count then starts at the restart.
  if (sim.has("velocity_evaluations")) s.evaluations = sim.readScalar<long>("velocity_evaluations");
  if (sim.has("step_control")) {  // older checkpoints: no controller state (displacement steps)
    const auto control = sim.read<double>("step_control");
    // (dt proposed, steps redone[, spectral radius: older checkpoints lack it]); the signs are
    // checked with every format's (Checkpoint.cpp)
    if (control.size() < 2 || control.size() > 3 || !(std::fabs(control[1]) < 9e18))
      throw std::runtime_error("malformed step_control");
    s.nextStep = control[0], s.rejectedSteps = static_cast<long>(control[1]);
    if (control.size() == 3) s.spectralRadius = control[2];
  }
  // Older checkpoints: redos without causes.
  if (sim.has("redo_causes")) s.redoCauses = sim.read<long>("redo_causes");
  s.kn = stiff[0], s.strainAtAdaptation = stiff[1], s.overlapInWindow = stiff[2];
  s.driftSinceBuild = drift[0], s.strainSinceBuild = drift[1];
  s.needBuild = sim.readScalar<int>("neighbor_rebuild_due");
  s.offsets = sim.read<int>("neighbor_offsets");
  s.neighbors = sim.read<int>("neighbors");
  s.xi = sim.read<double>("sliding_spring");
  s.psi = sim.read<double>("rolling_spring");
  s.flags = sim.read<int>("contact_flags");
  s.W = sim.read<double>("velocity_nonaffine");
  s.parts = sim.read<double>("velocity_parts");
  s.displacement = sim.read<double>("nonaffine_displacement");
  if (sim.has("solve_history")) {  // absent before the extrapolated warm start
    s.solveHistory = sim.readScalar<int>("solve_history");
    const auto times = sim.read<double>("solve_times");
    if (times.size() != 2) throw std::runtime_error("malformed solve_times");
    s.solveTimes = {times[0], times[1]};
    s.previousSolution = sim.read<double>("previous_solution");
  }
  if (sim.has("preconditioner_inverse")) {  // absent before refactor_interval
    s.pivotInverse = sim.read<double>("preconditioner_inverse");
    s.pivots = sim.read<double>("preconditioner_pivots");
    s.pivotLayout = sim.readScalar<int>("preconditioner_domains");
  }

  RunState& r = c.run;
  const CheckedGroup run = root.open("run");
  r.total = readInterval(run, "total");
  r.steady = readInterval(run, "steady");
  r.interval = readInterval(run, "interval");
  const auto schedule = run.read<double>("schedule");
  const auto lengths = run.read<long>("output_lengths");
  if (schedule.size() != 4 || lengths.size() != 2)
    throw std::runtime_error("malformed run schedule");
  r.startStrain = schedule[0], r.nextOutput = schedule[1], r.nextCheckpoint = schedule[2];
  r.wallSeconds = schedule[3];
  r.seriesBytes = lengths[0], r.frames = lengths[1];
  r.jammed = run.readScalar<int>("jammed");
  r.correlationSums = run.read<double>("correlation_sums");
  r.correlationCounts = run.read<double>("correlation_counts");
  const CheckedGroup samples = run.open("samples");
  // Checkpoints from before the rows' strain and stress parts were kept lack those columns.
  Samples::forEach(r.samples, [&](const char* name, std::vector<double>& v) {
    if (samples.has(name)) v = samples.read<double>(name);
  });
}

}  // namespace shearjam
