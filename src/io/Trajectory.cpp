// SPDX-License-Identifier: BSD-3-Clause
#include "io/Trajectory.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>

#include "io/TextFile.hpp"
#include "physics/ContactRecords.hpp"
#include "sim/HostCopy.hpp"
#include "sim/Version.hpp"

namespace shearjam {
namespace fs = std::filesystem;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kPosition = "particles/all/position";

enum class Shape { Scalar, Tensor, PerParticle, PerContact, PerContactVector, PerContactPair };

struct Element {
  std::string group;
  Shape shape;
  bool integer;
  const char* unit;
};

// Every time-dependent element of the file (H5MD "time-dependent data": step, time, value); the
// stress parts' come from their names (one per pair term).
const std::vector<Element>& elements() {
  static const std::vector<Element> all = [] {
    std::vector<Element> e = {
        {kPosition, Shape::PerParticle, false, "a"},
        {"particles/all/velocity", Shape::PerParticle, false, "a gammadot0"},
        {"particles/all/angular_velocity", Shape::PerParticle, false, "gammadot0"},
        {"particles/all/nonaffine_velocity_mean", Shape::PerParticle, false, "a gammadot0"},
        {"particles/all/box/edges", Shape::Tensor, false, "a"},
        {"observables/strain", Shape::Scalar, false, ""},
        {"observables/shear_rate", Shape::Scalar, false, "gammadot0"},
        {"observables/eta_r", Shape::Scalar, false, "eta0"},
        {"observables/N1", Shape::Scalar, false, "sigma0"},
        {"observables/N2", Shape::Scalar, false, "sigma0"},
        {"observables/pressure", Shape::Scalar, false, "sigma0"},
        {"observables/Z", Shape::Scalar, false, ""},
        {"observables/lees_edwards_offset", Shape::Scalar, false, "a"},
    };
    for (const char* part : kStressPartNames)
      e.push_back({std::string("observables/stress_") + part, Shape::Tensor, false, "sigma0"});
    e.insert(e.end(),
             {
                 {"observables/contacts/count", Shape::Scalar, true, ""},
                 {"connectivity/contacts", Shape::PerContactPair, true, ""},
                 {"observables/contacts/branch", Shape::PerContactVector, false, "a"},
                 {"observables/contacts/normal_force", Shape::PerContact, false, "F0"},
                 {"observables/contacts/tangential_force", Shape::PerContactVector, false, "F0"},
                 {"observables/contacts/rolling_torque", Shape::PerContactVector, false, "F0 a"},
                 {"observables/contacts/state", Shape::PerContact, true, ""},
                 {"observables/contacts/endpoints", Shape::PerContactVector, false, "a"},
             });
    return e;
  }();
  return all;
}

/// The shape of one frame (per-contact lists start empty and grow).
std::vector<hsize_t> cellsOf(Shape shape, hsize_t particles) {
  switch (shape) {
    case Shape::Tensor:
      return std::vector<hsize_t>{3, 3};
    case Shape::PerParticle:
      return std::vector<hsize_t>{particles, 3};
    case Shape::PerContact:
      return std::vector<hsize_t>(1, 0);
    case Shape::PerContactVector:
      return std::vector<hsize_t>{0, 3};
    case Shape::PerContactPair:
      return std::vector<hsize_t>{0, 2};
    default:
      return std::vector<hsize_t>();
  }
}

std::string valuePath(const std::string& group) {
  return group + "/value";
}

std::vector<double> tensor(const Sym3& s) {
  return {s.xx, s.xy, s.xz, s.xy, s.yy, s.yz, s.xz, s.yz, s.zz};
}

std::string slab(const std::string& file, const std::string& dataset,
                 const std::vector<hsize_t>& dims, long frame, hsize_t rows, hsize_t cols) {
  // HyperSlab: start, stride, count over the (frames × rows [× cols]) dataset.
  const bool matrix = dims.size() == 3;
  const std::string start = matrix ? fmt::format("{} 0 0", frame) : fmt::format("{} 0", frame);
  const std::string stride = matrix ? "1 1 1" : "1 1";
  const std::string count = matrix ? fmt::format("1 {} {}", rows, cols) : fmt::format("1 {}", rows);
  std::string full;
  for (hsize_t d : dims) full += (full.empty() ? "" : " ") + std::to_string(d);
  return fmt::format(
      "<DataItem ItemType=\"HyperSlab\" Type=\"HyperSlab\" Dimensions=\"{}\" "
      "NumberType=\"Float\" Precision=\"8\">\n"
      "<DataItem Dimensions=\"3 {}\" NumberType=\"UInt\" Format=\"XML\">{} {} {}</DataItem>\n"
      "<DataItem Dimensions=\"{}\" NumberType=\"Float\" Precision=\"8\" "
      "Format=\"HDF\">{}:/{}</DataItem>\n</DataItem>\n",
      matrix ? fmt::format("{} {}", rows, cols) : std::to_string(rows), dims.size(), start, stride,
      count, full, file, dataset);
}

}  // namespace

Frame Frame::capture(Simulation& sim) {
  Frame f;
  const double unit = sim.rateUnit();  // internal rate (and force) per reported unit
  f.step = sim.steps();
  f.time = sim.time() * unit;
  f.strain = sim.strain();
  f.box = sim.box();
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.configuration().x);
  auto W = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.velocities());
  const int N = static_cast<int>(x.extent(0));
  const double rate = sim.rate();
  for (int i = 0; i < N; ++i) {
    for (int d = 0; d < 3; ++d) f.position.push_back(x(i, d));
    // U = W + γ̇ y e_x, Ω = W_Ω − (γ̇/2) e_z, in units of aγ̇0 and γ̇0.
    f.velocity.insert(f.velocity.end(), {(W(6 * i, 0) + rate * x(i, 1)) / unit,
                                         W(6 * i + 1, 0) / unit, W(6 * i + 2, 0) / unit});
    f.angularVelocity.insert(
        f.angularVelocity.end(),
        {W(6 * i + 3, 0) / unit, W(6 * i + 4, 0) / unit, (W(6 * i + 5, 0) - 0.5 * rate) / unit});
  }
  const ContactRecords r = sim.forceNetwork();
  f.contacts = r.count;
  f.pair = rowMajor(r.pair);
  f.branch = rowMajor(r.branch);
  f.normalForce = toHostVector(r.normalForce);
  f.tangentialForce = rowMajor(r.tangentialForce);
  f.rollingTorque = rowMajor(r.rollingTorque);
  f.state = toHostVector(r.flags);
  for (double& v : f.normalForce) v /= unit;
  for (double& v : f.tangentialForce) v /= unit;
  for (double& v : f.rollingTorque) v /= unit;
  return f;
}

Trajectory Trajectory::create(const std::string& path, const std::vector<double>& radius,
                              const std::string& input) {
  Trajectory t(path);
  t.file_ = h5::openFile(path, h5::Mode::Create);
  const hid_t file = t.file_;
  const int N = static_cast<int>(radius.size());
  t.particles_ = N;
  {
    h5::Handle h5md = h5::createGroup(file, "h5md");
    h5::setAttribute(h5md, "version", std::vector<int>{1, 1});
    h5::Handle author = h5::createGroup(h5md, "author");
    const char* user = std::getenv("USER");
    h5::setAttribute(author, "name", std::string(user ? user : "unknown"));
    h5::Handle creator = h5::createGroup(h5md, "creator");
    h5::setAttribute(creator, "name", std::string("shearjam"));
    h5::setAttribute(creator, "version", versionNumber());
    h5::Handle le = h5::createGroup(h5md, "modules/lees_edwards");
    h5::setAttribute(le, "version", std::vector<int>{1, 0});
    h5::setAttribute(
        le, "description",
        std::string("Lees-Edwards shear: flow x, gradient y, vorticity z, u = gammadot y e_x. "
                    "particles/all/box/edges holds the sheared cell vectors as rows: "
                    "(Lx,0,0), (offset,Ly,0), (0,0,Lz). Positions are wrapped into the "
                    "orthogonal cell [0,Lx)x[0,Ly)x[0,Lz); the periodic image at y + Ly is "
                    "shifted by +offset in x (observables/lees_edwards_offset, in [0,Lx)). "
                    "observables/strain is the accumulated strain."));
  }
  {
    h5::Handle all = h5::createGroup(file, "particles/all");
    h5::writeArray(all, "radius", radius, {radius.size()});
    std::vector<int> species(N), id(N);
    double small = radius.empty() ? 1 : radius[0];
    for (double a : radius) small = std::min(small, a);
    for (int i = 0; i < N; ++i) species[i] = radius[i] > small * (1 + 1e-9) ? 1 : 0, id[i] = i;
    h5::writeArray(all, "species", species, {radius.size()});
    h5::writeArray(all, "id", id, {radius.size()});
    h5::Handle box = h5::createGroup(all, "box");
    h5::setAttribute(box, "dimension", std::vector<int>{3});
    h5::setAttribute(box, "boundary", std::vector<std::string>{"periodic", "periodic", "periodic"});
    h5::Handle parameters = h5::createGroup(file, "parameters");
    h5::setAttribute(parameters, "shearjam_input", input);
  }
  for (const Element& e : elements()) {
    h5::Handle group = h5::createGroup(file, e.group);
    const hid_t type = e.integer ? H5T_NATIVE_INT : H5T_NATIVE_DOUBLE;
    const hsize_t n = static_cast<hsize_t>(N);
    const bool grow = e.shape == Shape::PerContact || e.shape == Shape::PerContactVector ||
                      e.shape == Shape::PerContactPair;
    const std::vector<hsize_t> cells = cellsOf(e.shape, n);
    const double fill = e.integer ? (e.shape == Shape::PerContactPair ? -1.0 : 0.0) : kNaN;
    h5::FrameDataset value(group, "value", type, cells, grow, fill);
    if (*e.unit) {
      h5::Handle set(H5Dopen2(group, "value", H5P_DEFAULT), H5Dclose, "value");
      h5::setAttribute(set, "unit", std::string(e.unit));
    }
    if (e.group == kPosition) {
      h5::FrameDataset step(group, "step", H5T_NATIVE_LONG, {}, false, 0);
      h5::FrameDataset time(group, "time", H5T_NATIVE_DOUBLE, {}, false, kNaN);
    } else {
      for (const char* link : {"step", "time"})
        if (H5Lcreate_hard(file, (std::string(kPosition) + "/" + link).c_str(), group, link,
                           H5P_DEFAULT, H5P_DEFAULT) < 0)
          throw std::runtime_error(fmt::format("{}: cannot link {}/{}", path, e.group, link));
    }
    if (e.shape == Shape::PerContactPair)
      h5::setReferenceAttribute(group, "particles_group", file, "/particles/all");
  }
  t.openDatasets();
  t.writeXdmf();
  return t;
}

Trajectory Trajectory::resume(const std::string& path, long frames) {
  Trajectory t(path);
  t.file_ = h5::openFile(path, h5::Mode::ReadWrite);
  t.particles_ = static_cast<int>(h5::readArray<double>(t.file_, "particles/all/radius").size());
  t.openDatasets();
  for (auto& [name, set] : t.sets_) set.truncate(static_cast<hsize_t>(frames));
  t.strains_ = h5::readArray<double>(t.file_, "observables/strain/value");
  t.contactCounts_ = h5::readArray<int>(t.file_, "observables/contacts/count/value");
  if (h5::exists(t.file_, "xdmf/line_nodes"))
    t.lineNodes_ = static_cast<int>(h5::readArray<int>(t.file_, "xdmf/line_nodes").size() / 2);
  H5Fflush(t.file_, H5F_SCOPE_GLOBAL);
  t.writeXdmf();
  return t;
}

void Trajectory::openDatasets() {
  sets_.clear();
  for (const Element& e : elements())
    sets_.emplace(valuePath(e.group), h5::FrameDataset(file_, valuePath(e.group)));
  sets_.emplace("step", h5::FrameDataset(file_, std::string(kPosition) + "/step"));
  sets_.emplace("time", h5::FrameDataset(file_, std::string(kPosition) + "/time"));
}

void Trajectory::write(const Frame& f) {
  const hsize_t C = static_cast<hsize_t>(f.contacts);
  const double gamma = f.strain;
  auto set = [&](const char* group) -> h5::FrameDataset& { return sets_.at(valuePath(group)); };
  sets_.at("step").append(std::vector<long>{f.step});
  sets_.at("time").append(std::vector<double>{f.time});
  set(kPosition).append(f.position);
  set("particles/all/velocity").append(f.velocity);
  set("particles/all/angular_velocity").append(f.angularVelocity);
  set("particles/all/nonaffine_velocity_mean")
      .append(f.meanNonaffineVelocity.empty() ? std::vector<double>(f.position.size(), kNaN)
                                              : f.meanNonaffineVelocity);
  set("particles/all/box/edges")
      .append(std::vector<double>{f.box.Lx, 0, 0, f.box.offset, f.box.Ly, 0, 0, 0, f.box.Lz});
  const std::pair<const char*, double> scalars[] = {
      {"observables/strain", gamma}, {"observables/shear_rate", f.shearRate},
      {"observables/eta_r", f.etaR}, {"observables/N1", f.N1},
      {"observables/N2", f.N2},      {"observables/pressure", f.pressure},
      {"observables/Z", f.Z},        {"observables/lees_edwards_offset", f.box.offset}};
  for (const auto& [group, v] : scalars) set(group).append(std::vector<double>{v});
  for (int p = 0; p < kStressParts; ++p)
    set((std::string("observables/stress_") + kStressPartNames[p]).c_str())
        .append(tensor(f.stress.part[p]));
  set("observables/contacts/count").append(std::vector<int>{f.contacts});
  set("connectivity/contacts").append(f.pair, C);
  set("observables/contacts/branch").append(f.branch, C);
  set("observables/contacts/normal_force").append(f.normalForce, C);
  set("observables/contacts/tangential_force").append(f.tangentialForce, C);
  set("observables/contacts/rolling_torque").append(f.rollingTorque, C);
  set("observables/contacts/state").append(f.state, C);
  std::vector<double> ends;
  ends.reserve(6 * C);
  for (hsize_t c = 0; c < C; ++c) {
    const int i = f.pair[2 * c];
    for (int d = 0; d < 3; ++d) ends.push_back(f.position[3 * i + d]);
    for (int d = 0; d < 3; ++d) ends.push_back(f.position[3 * i + d] + f.branch[3 * c + d]);
  }
  set("observables/contacts/endpoints").append(ends, 2 * C);
  if (f.contacts > lineNodes_) {
    // XDMF line connectivity 0 1, 2 3, ... over the endpoints (ParaView needs it as data).
    lineNodes_ = std::max(f.contacts, 2 * lineNodes_);
    if (h5::exists(file_, "xdmf/line_nodes")) H5Ldelete(file_, "xdmf/line_nodes", H5P_DEFAULT);
    h5::Handle group =
        h5::exists(file_, "xdmf") ? h5::openGroup(file_, "xdmf") : h5::createGroup(file_, "xdmf");
    std::vector<int> nodes(2 * static_cast<size_t>(lineNodes_));
    for (size_t k = 0; k < nodes.size(); ++k) nodes[k] = static_cast<int>(k);
    h5::writeArray(group, "line_nodes", nodes, {static_cast<hsize_t>(lineNodes_), 2}, true);
  }
  strains_.push_back(gamma);
  contactCounts_.push_back(f.contacts);
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0)
    throw std::runtime_error(fmt::format("{}: cannot flush", path_));
}

Trajectory::~Trajectory() {
  if (file_.id() < 0) return;  // moved from
  try {
    writeXdmf();
  } catch (const std::exception& e) {
    std::cerr << "warning: " << e.what() << '\n';
  }
}

void Trajectory::writeXdmf() const {
  const fs::path h5(path_);
  const fs::path xdmf = fs::path(h5).replace_extension(".xdmf");
  const std::string name = h5.filename().string();
  const hsize_t N = static_cast<hsize_t>(particles_);
  auto dims = [&](const char* group) { return sets_.at(valuePath(group)).dims(); };
  std::string t =
      "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      "<Xdmf Version=\"2.0\">\n<Domain>\n"
      "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (long k = 0; k < frames(); ++k) {
    t += fmt::format(
        "<Grid Name=\"particles_{}\" GridType=\"Uniform\">\n<Time Value=\"{:.10g}\"/>\n"
        "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" NodesPerElement=\"1\"/>\n"
        "<Geometry GeometryType=\"XYZ\">\n{}</Geometry>\n",
        k, strains_[k], N, slab(name, valuePath(kPosition), dims(kPosition), k, N, 3));
    t += fmt::format(
        "<Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
        "<DataItem Dimensions=\"{}\" NumberType=\"Float\" Precision=\"8\" "
        "Format=\"HDF\">{}:/particles/all/radius</DataItem>\n</Attribute>\n",
        N, name);
    for (const char* v : {"velocity", "angular_velocity", "nonaffine_velocity_mean"}) {
      const std::string group = std::string("particles/all/") + v;
      t += fmt::format(
          "<Attribute Name=\"{}\" AttributeType=\"Vector\" Center=\"Node\">\n{}"
          "</Attribute>\n",
          v, slab(name, group + "/value", dims(group.c_str()), k, N, 3));
    }
    t += "</Grid>\n";
  }
  t += "</Grid>\n<Grid Name=\"contacts\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (long k = 0; k < frames(); ++k) {
    const hsize_t C = static_cast<hsize_t>(contactCounts_[k]);
    if (C == 0) continue;  // a grid without cells: nothing to draw
    t += fmt::format(
        "<Grid Name=\"contacts_{}\" GridType=\"Uniform\">\n<Time Value=\"{:.10g}\"/>\n"
        "<Topology TopologyType=\"Polyline\" NumberOfElements=\"{}\" NodesPerElement=\"2\">\n"
        "<DataItem ItemType=\"HyperSlab\" Type=\"HyperSlab\" Dimensions=\"{} 2\" "
        "NumberType=\"Int\">\n"
        "<DataItem Dimensions=\"3 2\" NumberType=\"UInt\" Format=\"XML\">0 0 1 1 {} 2"
        "</DataItem>\n"
        "<DataItem Dimensions=\"{} 2\" NumberType=\"Int\" Format=\"HDF\">{}:/xdmf/line_nodes"
        "</DataItem>\n</DataItem>\n</Topology>\n<Geometry GeometryType=\"XYZ\">\n{}</Geometry>\n",
        k, strains_[k], C, C, C, lineNodes_, name,
        slab(name, "observables/contacts/endpoints/value", dims("observables/contacts/endpoints"),
             k, 2 * C, 3));
    t += fmt::format(
        "<Attribute Name=\"normal_force\" AttributeType=\"Scalar\" Center=\"Cell\">\n{}"
        "</Attribute>\n<Attribute Name=\"tangential_force\" AttributeType=\"Vector\" "
        "Center=\"Cell\">\n{}</Attribute>\n</Grid>\n",
        slab(name, "observables/contacts/normal_force/value",
             dims("observables/contacts/normal_force"), k, C, 1),
        slab(name, "observables/contacts/tangential_force/value",
             dims("observables/contacts/tangential_force"), k, C, 3));
  }
  t += "</Grid>\n</Domain>\n</Xdmf>\n";
  writeFileAtomically(xdmf, t);
}

}  // namespace shearjam
