// SPDX-License-Identifier: BSD-3-Clause
#include "io/Checkpoint.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "io/Digest.hpp"
#include "io/Hdf5.hpp"
#include "sim/RedoDiagnosis.hpp"

namespace shearjam {
namespace fs = std::filesystem;
namespace {

// 3: sealed (the file's bytes after its 512-byte user block have their count and digest in it,
// checked before HDF5 opens the file). 2: every dataset carries the digest of its values
// (attribute kChecksum), the file one of its attributes (still in 3). 1: no checksums (still
// read, with a warning).
constexpr int kFormatVersion = 3;
constexpr std::size_t kSealBytes = 512;
constexpr const char* kSealMagic = "shearjam checkpoint seal\n";
constexpr const char* kChecksum = "fnv1a64";
constexpr const char* kAttributesChecksum = "attributes_fnv1a64";

std::vector<hsize_t> dims1(size_t n) {
  return {static_cast<hsize_t>(n)};
}

/// A group whose datasets carry checksums: written beside each dataset, checked on each read, so
/// damaged data bytes are refused by name instead of restarting from wrong positions.
class CheckedGroup {
 public:
  CheckedGroup(h5::Handle group, std::string path, bool verify)
      : group_(std::move(group)), path_(std::move(path)), verify_(verify) {}
  CheckedGroup create(const std::string& name) const {
    return CheckedGroup(h5::createGroup(group_, name), path_ + name + "/", verify_);
  }
  CheckedGroup open(const std::string& name) const {
    return CheckedGroup(h5::openGroup(group_, name), path_ + name + "/", verify_);
  }
  bool has(const std::string& name) const { return h5::exists(group_, name); }

  template <class T>
  void write(const std::string& name, const std::vector<T>& v, const std::vector<hsize_t>& dims) {
    h5::writeArray(group_, name, v, dims);
    h5::setAttribute(h5::openDataset(group_, name), kChecksum, Digest().add(v).value());
  }
  template <class T>
  void writeScalar(const std::string& name, T value) {
    write(name, std::vector<T>{value}, {});
  }

  template <class T>
  std::vector<T> read(const std::string& name) const {
    std::vector<T> v = h5::readArray<T>(group_, name);
    if (!verify_) return v;
    const auto stored = h5::uint64Attribute(h5::openDataset(group_, name), kChecksum);
    if (!stored) throw std::runtime_error(fmt::format("dataset {}{} has no checksum", path_, name));
    if (*stored != Digest().add(v).value())
      throw std::runtime_error(fmt::format(
          "dataset {}{} fails its checksum: the file is damaged (restart from an intact copy)",
          path_, name));
    return v;
  }
  template <class T>
  T readScalar(const std::string& name) const {
    const std::vector<T> v = read<T>(name);
    if (v.size() != 1) throw std::runtime_error(fmt::format("{}{}: not a scalar", path_, name));
    return v[0];
  }

 private:
  h5::Handle group_;
  std::string path_;  ///< "/simulation/" etc., for the messages
  bool verify_;
};

std::uint64_t attributesDigest(const Checkpoint& c) {
  return Digest().add(c.input).add(c.backend).add(std::vector<int>{c.threads}).value();
}

void writeInterval(CheckedGroup& loc, const std::string& name, const Interval& v) {
  std::vector<double> d{v.time, v.strain, v.maxOverlap};
  for (const Sym3& s : v.part) d.insert(d.end(), {s.xx, s.yy, s.zz, s.xy, s.xz, s.yz});
  loc.write(name + "_sums", d, dims1(d.size()));
  loc.write(name + "_counts", std::vector<long>{v.steps, v.cgIterations}, {2});
}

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

/// Digest and count of the bytes of `path` from kSealBytes on.
std::uint64_t digestAfterSeal(const std::string& path, std::uintmax_t& bytes) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(kSealBytes));
  Digest d;
  std::vector<char> chunk(1 << 20);
  bytes = 0;
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    d.add(chunk.data(), got);
    bytes += got;
  }
  return d.value();
}

/// True if `path` is sealed and its bytes match the seal; throws if the seal does not match;
/// false for an unsealed (format 1 or 2) file.
bool checkSeal(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(kSealBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (head.rfind(kSealMagic, 0) != 0) return false;
  unsigned long long count = 0, digest = 0;
  const std::string fields = head.substr(std::string(kSealMagic).size());
  if (std::sscanf(fields.c_str(), "bytes %llu\nfnv1a64 %16llx\n", &count, &digest) != 2)
    throw std::runtime_error(fmt::format("{}: damaged: its seal is unreadable", path));
  std::uintmax_t bytes = 0;
  const std::uint64_t actual = digestAfterSeal(path, bytes);
  if (bytes != count || actual != digest)
    throw std::runtime_error(fmt::format(
        "{}: damaged: its {} bytes differ from the {} sealed when it was written (changed or "
        "cut since); not read, so none of its data can be used",
        path, bytes, count));
  return true;
}

void syncPath(const fs::path& p, int flags) {
  const int fd = ::open(p.c_str(), flags);
  if (fd < 0) return;  // a file system without directory fsync: the rename is still atomic
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void writeCheckpoint(const std::string& path, const Checkpoint& c) {
  const fs::path target(path), tmp(path + ".tmp");
  {
    h5::Handle file = h5::openFile(tmp.string(), h5::Mode::Create, kSealBytes);
    h5::setAttribute(file, "format", std::string("shearjam checkpoint"));
    h5::setAttribute(file, "format_version", std::vector<int>{kFormatVersion});
    h5::setAttribute(file, "input", c.input);
    h5::setAttribute(file, "threads", std::vector<int>{c.threads});
    h5::setAttribute(file, "backend", c.backend);
    h5::setAttribute(file, kAttributesChecksum, attributesDigest(c));
    const CheckedGroup root(h5::openGroup(file, "/"), "/", true);

    const SimulationState& s = c.sim;
    CheckedGroup sim = root.create("simulation");
    const size_t N = s.radius.size();
    sim.write("position", s.x, {N, 3});
    sim.write("radius", s.radius, dims1(N));
    sim.write("box", std::vector<double>{s.box.Lx, s.box.Ly, s.box.Lz, s.box.offset}, {4});
    sim.write("clock", std::vector<double>{s.strain, s.time, s.rate, s.rateChange}, {4});
    sim.writeScalar("steps", s.steps);
    sim.writeScalar("velocity_evaluations", s.evaluations);
    sim.write(
        "step_control",
        std::vector<double>{s.nextStep, static_cast<double>(s.rejectedSteps), s.spectralRadius},
        {3});
    if (!s.redoCauses.empty()) sim.write("redo_causes", s.redoCauses, dims1(s.redoCauses.size()));
    sim.write("stiffness_control",
              std::vector<double>{s.kn, s.strainAtAdaptation, s.overlapInWindow}, {3});
    sim.write("neighbor_drift", std::vector<double>{s.driftSinceBuild, s.strainSinceBuild}, {2});
    sim.writeScalar("neighbor_rebuild_due", s.needBuild);
    sim.write("neighbor_offsets", s.offsets, dims1(s.offsets.size()));
    sim.write("neighbors", s.neighbors, dims1(s.neighbors.size()));
    sim.write("sliding_spring", s.xi, {s.neighbors.size(), 3});
    sim.write("rolling_spring", s.psi, {s.neighbors.size(), 3});
    sim.write("contact_flags", s.flags, dims1(s.flags.size()));
    sim.write("velocity_nonaffine", s.W, dims1(s.W.size()));
    sim.write("velocity_parts", s.parts, dims1(s.parts.size()));
    sim.write("nonaffine_displacement", s.displacement, dims1(s.displacement.size()));
    sim.writeScalar("solve_history", s.solveHistory);
    sim.write("solve_times", std::vector<double>(s.solveTimes.begin(), s.solveTimes.end()), {2});
    sim.write("previous_solution", s.previousSolution, dims1(s.previousSolution.size()));
    sim.write("preconditioner_inverse", s.pivotInverse, dims1(s.pivotInverse.size()));
    sim.write("preconditioner_pivots", s.pivots, dims1(s.pivots.size()));
    sim.writeScalar("preconditioner_domains", s.pivotLayout);

    const RunState& r = c.run;
    CheckedGroup run = root.create("run");
    writeInterval(run, "total", r.total);
    writeInterval(run, "steady", r.steady);
    writeInterval(run, "interval", r.interval);
    run.write("schedule",
              std::vector<double>{r.startStrain, r.nextOutput, r.nextCheckpoint, r.wallSeconds},
              {4});
    run.write("output_lengths", std::vector<long>{r.seriesBytes, r.frames}, {2});
    run.writeScalar("jammed", r.jammed);
    run.write("correlation_sums", r.correlationSums, dims1(r.correlationSums.size()));
    run.write("correlation_counts", r.correlationCounts, dims1(r.correlationCounts.size()));
    CheckedGroup samples = run.create("samples");
    Samples copy = r.samples;
    copy.forEach([&](const char* name, const std::vector<double>& v) {
      samples.write(name, v, dims1(v.size()));
    });
    if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0)
      throw std::runtime_error(fmt::format("{}: cannot flush", tmp.string()));
  }
  sealCheckpoint(tmp.string());
  syncPath(tmp, O_RDONLY);
  fs::rename(tmp, target);
  syncPath(target.parent_path().empty() ? fs::path(".") : target.parent_path(), O_RDONLY);
}

void sealCheckpoint(const std::string& path) {
  {  // a file without a user block starts with HDF5's superblock, which a seal would overwrite
    std::ifstream in(path, std::ios::binary);
    char start[8] = {};
    in.read(start, sizeof start);
    if (std::string(start, sizeof start) == std::string("\x89HDF\r\n\x1a\n", 8))
      throw std::runtime_error(fmt::format("{}: no user block to seal (format 1 or 2)", path));
  }
  std::uintmax_t bytes = 0;
  const std::uint64_t digest = digestAfterSeal(path, bytes);
  std::string head = fmt::format("{}bytes {}\nfnv1a64 {:016x}\n", kSealMagic, bytes, digest);
  head.resize(kSealBytes, '\0');
  std::fstream out(path, std::ios::binary | std::ios::in | std::ios::out);
  out.seekp(0);
  out.write(head.data(), static_cast<std::streamsize>(head.size()));
  if (!out.flush()) throw std::runtime_error(fmt::format("{}: cannot write its seal", path));
}

Checkpoint readCheckpoint(const std::string& path) {
  const bool sealed = checkSeal(path);  // before HDF5 sees a byte of it
  h5::Handle file = h5::openFile(path, h5::Mode::Read);
  Checkpoint c;
  try {
    if (h5::stringAttribute(file, "format") != "shearjam checkpoint")
      throw std::runtime_error("not a shearjam checkpoint");
    const long version = h5::integerAttribute(file, "format_version");
    if (version > kFormatVersion)
      throw std::runtime_error(fmt::format("format version {}, newer than this shearjam reads ({})",
                                           version, kFormatVersion));
    if (version >= 3 && !sealed)
      throw std::runtime_error(fmt::format("format {} without its seal", version));
    const bool verify = version >= 2;
    if (!verify)
      std::cerr << fmt::format(
          "warning: {}: a checkpoint of format {}, from before checkpoints carried checksums: "
          "its data cannot be checked for damage\n",
          path, version);
    c.input = h5::stringAttribute(file, "input");
    c.backend = h5::stringAttribute(file, "backend");
    c.threads = static_cast<int>(h5::integerAttribute(file, "threads"));
    if (verify) {
      const auto stored = h5::uint64Attribute(file, kAttributesChecksum);
      if (!stored || *stored != attributesDigest(c))
        throw std::runtime_error(
            "its attributes (input, threads, backend) fail their checksum: the file is damaged");
    }
    const CheckedGroup root(h5::openGroup(file, "/"), "/", verify);
    SimulationState& s = c.sim;
    const CheckedGroup sim = root.open("simulation");
    s.x = sim.read<double>("position");
    s.radius = sim.read<double>("radius");
    if (s.x.size() != 3 * s.radius.size())  // configurationOf reads 3 per radius
      throw std::runtime_error("position and radius hold different particle counts");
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
    if (sim.has("velocity_evaluations")) {
      s.evaluations = sim.readScalar<long>("velocity_evaluations");
      if (s.evaluations < 0) throw std::runtime_error("malformed velocity_evaluations");
    }
    if (sim.has("step_control")) {  // older checkpoints: no controller state (displacement steps)
      const auto control = sim.read<double>("step_control");
      // (dt proposed, steps redone[, spectral radius: older checkpoints lack it])
      if (control.size() < 2 || control.size() > 3 || !(control[0] >= 0) ||
          !(control[1] >= 0 && control[1] < 9e18) || (control.size() == 3 && !(control[2] >= 0)))
        throw std::runtime_error("malformed step_control");
      s.nextStep = control[0], s.rejectedSteps = static_cast<long>(control[1]);
      if (control.size() == 3) s.spectralRadius = control[2];
    }
    if (sim.has("redo_causes")) {  // older checkpoints: redos without causes
      s.redoCauses = sim.read<long>("redo_causes");
      for (long v : s.redoCauses)
        if (v < 0 || s.redoCauses.size() != kRedoCauses)
          throw std::runtime_error("malformed redo_causes");
    }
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
    r.samples.forEach([&](const char* name, std::vector<double>& v) {
      if (samples.has(name)) v = samples.read<double>(name);
    });
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: not a valid checkpoint ({})", path, e.what()));
  }
  return c;
}

Configuration configurationOf(const SimulationState& s) {
  const int N = s.particles();
  Configuration c;
  c.box = s.box;
  c.strain = s.strain;
  c.x = Positions("Configuration::x", N);
  c.radius = View1<double>("Configuration::radius", N);
  auto x = Kokkos::create_mirror_view(c.x);
  auto a = Kokkos::create_mirror_view(c.radius);
  for (int i = 0; i < N; ++i) {
    for (int d = 0; d < 3; ++d) x(i, d) = s.x[3 * i + d];
    a(i) = s.radius[i];
  }
  Kokkos::deep_copy(c.x, x);
  Kokkos::deep_copy(c.radius, a);
  return c;
}

}  // namespace shearjam
