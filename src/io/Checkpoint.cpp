// SPDX-License-Identifier: BSD-3-Clause
#include "io/Checkpoint.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <type_traits>

#include "io/CheckedGroup.hpp"
#include "io/CheckpointLegacy.hpp"
#include "io/Digest.hpp"
#include "io/Hdf5.hpp"
#include "sim/RedoDiagnosis.hpp"

namespace shearjam {
namespace fs = std::filesystem;
namespace {

// 4: every variable its own dataset, in its component's group (forEachDataset of
// SimulationState and RunState: /simulation/clock/strain, /run/total/stress_contact, ...). 3:
// sealed (the file's bytes after its 512-byte user block have their count and digest in it,
// checked before HDF5 opens the file). 2: every dataset carries the digest of its values
// (attribute kChecksum), the file one of its attributes (still in 3). 1: no checksums (still
// read, with a warning). 1–3 pack each component into unnamed arrays (CheckpointLegacy.cpp).
constexpr int kFormatVersion = 4;
constexpr std::size_t kSealBytes = 512;
constexpr const char* kSealMagic = "shearjam checkpoint seal\n";
constexpr const char* kAttributesChecksum = "attributes_fnv1a64";

std::uint64_t attributesDigest(const Checkpoint& c) {
  return Digest().add(c.input).add(c.backend).add(std::vector<int>{c.threads}).value();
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

/// Writes each dataset forEachDataset names into its component's group (made on first use).
class DatasetWriter {
 public:
  explicit DatasetWriter(CheckedGroup top) : top_(std::move(top)) {}
  template <class T>
  void operator()(const DatasetName& d, const T& v) {
    auto it = groups_.find(d.group);
    if (it == groups_.end()) it = groups_.emplace(d.group, top_.create(d.group)).first;
    CheckedGroup& g = it->second;
    if constexpr (std::is_arithmetic_v<T>) {
      g.writeScalar(d.name, v);
    } else if constexpr (std::is_same_v<T, Sym3>) {
      g.write(d.name, std::vector<double>{v.xx, v.yy, v.zz, v.xy, v.xz, v.yz}, {6});
    } else if constexpr (std::is_same_v<T, std::array<double, 2>>) {
      g.write(d.name, std::vector<double>(v.begin(), v.end()), {2});
    } else {
      const auto columns = static_cast<hsize_t>(d.columns);
      g.write(d.name, v,
              columns > 1 ? std::vector<hsize_t>{v.size() / columns, columns} : dims1(v.size()));
    }
  }

 private:
  CheckedGroup top_;
  std::map<std::string, CheckedGroup> groups_;
};

/// Reads each dataset forEachDataset names; a missing one is an error unless it is optional, and
/// so is one the list does not name (a newer build's variable, say a new stress part, whose
/// value this build would drop): finish() checks.
class DatasetReader {
 public:
  explicit DatasetReader(CheckedGroup top) : top_(std::move(top)) {}
  template <class T>
  void operator()(const DatasetName& d, T& v) {
    known_[d.group].insert(d.name);
    const CheckedGroup* g = group(d.group);
    if (!g || !g->has(d.name)) {
      if (d.optional) return;
      throw std::runtime_error(
          fmt::format("dataset {}{}/{} is missing", top_.path(), d.group, d.name));
    }
    auto values = [&](std::size_t n) {
      std::vector<double> x = g->template read<double>(d.name);
      if (x.size() != n)
        throw std::runtime_error(fmt::format("dataset {}{}/{}: {} values, not {}", top_.path(),
                                             d.group, d.name, x.size(), n));
      return x;
    };
    if constexpr (std::is_arithmetic_v<T>) {
      v = g->template readScalar<T>(d.name);
    } else if constexpr (std::is_same_v<T, Sym3>) {
      const auto x = values(6);
      v = Sym3{x[0], x[1], x[2], x[3], x[4], x[5]};
    } else if constexpr (std::is_same_v<T, std::array<double, 2>>) {
      const auto x = values(2);
      v = {x[0], x[1]};
    } else {
      v = g->template read<typename T::value_type>(d.name);
      if (v.size() % static_cast<std::size_t>(d.columns) != 0)
        throw std::runtime_error(fmt::format("dataset {}{}/{}: {} values, not rows of {}",
                                             top_.path(), d.group, d.name, v.size(), d.columns));
    }
  }

  void finish() const {
    for (const std::string& g : top_.members()) {
      const auto k = known_.find(g);
      if (k == known_.end())
        throw std::runtime_error(
            fmt::format("{}{}: a group this build does not know", top_.path(), g));
      for (const std::string& name : top_.open(g).members())
        if (!k->second.count(name))
          throw std::runtime_error(
              fmt::format("dataset {}{}/{}: not one this build knows (written by a newer one?)",
                          top_.path(), g, name));
    }
  }

 private:
  const CheckedGroup* group(const std::string& name) {
    auto it = groups_.find(name);
    if (it == groups_.end())
      it = groups_.emplace(name, top_.has(name) ? std::optional(top_.open(name)) : std::nullopt)
               .first;
    return it->second ? &*it->second : nullptr;
  }
  CheckedGroup top_;
  std::map<std::string, std::optional<CheckedGroup>> groups_;
  std::map<std::string, std::set<std::string>> known_;
};

/// The checks a state read from any format must pass before a Simulation takes it (the sizes
/// of the neighbor arrays are checked there, by Simulation::restore).
void validate(const SimulationState& s) {
  if (s.x.size() != 3 * s.radius.size())  // configurationOf reads 3 per radius
    throw std::runtime_error("position and radius hold different particle counts");
  if (s.evaluations < 0) throw std::runtime_error("malformed velocity_evaluations");
  if (!(s.nextStep >= 0) || s.rejectedSteps < 0 || !(s.spectralRadius >= 0))
    throw std::runtime_error("malformed step_control");
  if (!s.redoCauses.empty() && s.redoCauses.size() != kRedoCauses)
    throw std::runtime_error("malformed redo_causes");
  for (long v : s.redoCauses)
    if (v < 0) throw std::runtime_error("malformed redo_causes");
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

    DatasetWriter sim(root.create("simulation")), run(root.create("run"));
    forEachDataset(c.sim, sim);
    forEachDataset(c.run, run);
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
    if (version >= 4) {
      DatasetReader sim(root.open("simulation")), run(root.open("run"));
      forEachDataset(c.sim, sim);
      forEachDataset(c.run, run);
      sim.finish(), run.finish();
    } else {
      readLegacyCheckpoint(root, c);
    }
    validate(c.sim);
    c.run.samples.zeroMissingParts();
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
