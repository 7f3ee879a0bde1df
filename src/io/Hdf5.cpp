// SPDX-License-Identifier: BSD-3-Clause
#include "io/Hdf5.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <mutex>

namespace shearjam::h5 {
namespace {

/// Our exceptions carry the diagnostic; HDF5's own error stack printing would only add noise.
void silenceLibrary() {
  static std::once_flag once;
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error(fmt::format("HDF5: {} failed", what));
}

Handle dataspace(const std::vector<hsize_t>& dims) {
  if (dims.empty()) return Handle(H5Screate(H5S_SCALAR), H5Sclose, "scalar dataspace");
  return Handle(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
                "dataspace");
}

std::vector<hsize_t> shapeOf(hid_t set, const std::string& name) {
  Handle space(H5Dget_space(set), H5Sclose, "dataspace of " + name);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(static_cast<size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

/// A corrupt header can claim any size: refuse `bytes` the file of `obj` cannot hold (deflate
/// expands at most 1032-fold) before allocating them.
void checkFits(hid_t obj, double bytes, bool filtered, const std::string& name) {
  Handle file(H5Iget_file_id(obj), H5Fclose, "file of " + name);
  hsize_t fileBytes = 0;
  check(H5Fget_filesize(file, &fileBytes), "size of the file of " + name);
  if (bytes > static_cast<double>(fileBytes) * (filtered ? 1032 : 1))
    throw std::runtime_error(
        fmt::format("HDF5 {}: claims {:.3g} bytes, more than its file of {} "
                    "bytes can hold",
                    name, bytes, fileBytes));
}

}  // namespace

Handle::Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
  if (id < 0) throw std::runtime_error(fmt::format("HDF5: cannot open {}", what));
}

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_, close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

void Handle::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = -1;
}

Handle openFile(const std::string& path, Mode mode, std::size_t userBlock) {
  silenceLibrary();
  hid_t id = -1;
  if (mode == Mode::Create) {
    Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "file creation properties");
    if (userBlock > 0) check(H5Pset_userblock(fcpl, userBlock), "user block of " + path);
    id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, H5P_DEFAULT);
  } else
    id = H5Fopen(path.c_str(), mode == Mode::Read ? H5F_ACC_RDONLY : H5F_ACC_RDWR, H5P_DEFAULT);
  if (id < 0)
    throw std::runtime_error(
        fmt::format("{}: cannot {} it as HDF5", path, mode == Mode::Create ? "create" : "open"));
  return Handle(id, H5Fclose, path);
}

Handle createGroup(hid_t loc, const std::string& path) {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "link property list");
  check(H5Pset_create_intermediate_group(lcpl, 1), "intermediate groups");
  return Handle(H5Gcreate2(loc, path.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                "new group " + path);
}

Handle openGroup(hid_t loc, const std::string& path) {
  return Handle(H5Gopen2(loc, path.c_str(), H5P_DEFAULT), H5Gclose, "group " + path);
}

Handle openDataset(hid_t loc, const std::string& path) {
  return Handle(H5Dopen2(loc, path.c_str(), H5P_DEFAULT), H5Dclose, "dataset " + path);
}

std::vector<std::string> memberNames(hid_t group) {
  H5G_info_t info;
  if (H5Gget_info(group, &info) < 0) throw std::runtime_error("cannot list an HDF5 group");
  std::vector<std::string> names;
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t n =
        H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (n < 0) throw std::runtime_error("cannot read a member name of an HDF5 group");
    std::string name(static_cast<std::size_t>(n) + 1, '\0');
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(n));
    names.push_back(name);
  }
  return names;
}

bool exists(hid_t loc, const std::string& path) {
  // Every prefix must exist before H5Lexists may be asked about the next.
  size_t pos = 0;
  while (true) {
    pos = path.find('/', pos + 1);
    const std::string prefix = path.substr(0, pos);
    if (!prefix.empty() && H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

template <>
hid_t typeOf<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
hid_t typeOf<float>() {
  return H5T_NATIVE_FLOAT;
}
template <>
hid_t typeOf<int>() {
  return H5T_NATIVE_INT;
}
template <>
hid_t typeOf<long>() {
  return H5T_NATIVE_LONG;
}
template <>
hid_t typeOf<unsigned char>() {
  return H5T_NATIVE_UCHAR;
}

template <class T>
void writeArray(hid_t loc, const std::string& name, const std::vector<T>& data,
                const std::vector<hsize_t>& dims, bool compress) {
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  if (count != data.size())
    throw std::logic_error(
        fmt::format("HDF5 {}: {} values for {} cells", name, data.size(), count));
  Handle space = dataspace(dims);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "dataset properties");
  if (compress && count > 0 && !dims.empty()) {
    std::vector<hsize_t> chunk = dims;
    // Chunks of at most ~1 MiB along the first dimension.
    const hsize_t row = count / dims[0];
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], (1u << 20) / sizeof(T) / row));
    check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), "chunk " + name);
    check(H5Pset_deflate(dcpl, 4), "deflate " + name);
  }
  Handle set(H5Dcreate2(loc, name.c_str(), typeOf<T>(), space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
             H5Dclose, "new dataset " + name);
  if (count > 0)
    check(H5Dwrite(set, typeOf<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "write " + name);
}

template <class T>
std::vector<T> readArray(hid_t loc, const std::string& name, std::vector<hsize_t>* dimsOut) {
  Handle set(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose, "dataset " + name);
  const std::vector<hsize_t> dims = shapeOf(set, name);
  // A corrupt header can also claim an element of gigabytes (which HDF5's conversion buffer
  // would allocate) or a type that is no number: only integers or floats of at most 8 bytes
  // are read (HDF5 converts between those).
  Handle stored(H5Dget_type(set), H5Tclose, "type of " + name);
  const std::size_t element = H5Tget_size(stored);
  const H5T_class_t kind = H5Tget_class(stored);
  if ((kind != H5T_INTEGER && kind != H5T_FLOAT) || element == 0 || element > 8)
    throw std::runtime_error(fmt::format(
        "HDF5 {}: stored as a {}-byte {}, expected integers or floats of 8 bytes at most", name,
        element,
        kind == H5T_INTEGER ? "integer"
        : kind == H5T_FLOAT ? "float"
                            : "non-number"));
  double bytes = sizeof(T);  // in double: a corrupt shape's product may overflow hsize_t
  for (hsize_t d : dims) bytes *= static_cast<double>(d);
  Handle dcpl(H5Dget_create_plist(set), H5Pclose, "properties of " + name);
  checkFits(set, bytes, H5Pget_nfilters(dcpl) > 0, name);
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  std::vector<T> data(count);
  if (count > 0)
    check(H5Dread(set, typeOf<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "read " + name);
  if (dimsOut) *dimsOut = dims;
  return data;
}

template <class T>
T readScalar(hid_t loc, const std::string& name) {
  const std::vector<T> v = readArray<T>(loc, name);
  if (v.size() != 1) throw std::runtime_error(fmt::format("HDF5 {}: not a scalar", name));
  return v[0];
}

#define SHEARJAM_H5_INSTANTIATE(T)                                                        \
  template void writeArray<T>(hid_t, const std::string&, const std::vector<T>&,           \
                              const std::vector<hsize_t>&, bool);                         \
  template std::vector<T> readArray<T>(hid_t, const std::string&, std::vector<hsize_t>*); \
  template T readScalar<T>(hid_t, const std::string&);                                    \
  template void FrameDataset::append<T>(const std::vector<T>&, hsize_t);

namespace {
Handle stringType(size_t length) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(type, std::max<size_t>(length, 1)), "string size");
  check(H5Tset_strpad(type, H5T_STR_NULLTERM), "string padding");
  return type;
}

void writeAttribute(hid_t loc, const std::string& name, hid_t type,
                    const std::vector<hsize_t>& dims, const void* data) {
  if (H5Aexists(loc, name.c_str()) > 0) check(H5Adelete(loc, name.c_str()), "replace " + name);
  Handle space = dataspace(dims);
  Handle attr(H5Acreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "new attribute " + name);
  check(H5Awrite(attr, type, data), "write attribute " + name);
}
}  // namespace

void setAttribute(hid_t loc, const std::string& name, const std::string& value) {
  Handle type = stringType(value.size() + 1);
  writeAttribute(loc, name, type, {}, value.c_str());
}

void setAttribute(hid_t loc, const std::string& name, const std::vector<std::string>& values) {
  size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size() + 1);
  std::vector<char> buffer(width * values.size(), '\0');
  for (size_t k = 0; k < values.size(); ++k)
    std::memcpy(buffer.data() + k * width, values[k].data(), values[k].size());
  Handle type = stringType(width);
  writeAttribute(loc, name, type, {values.size()}, buffer.data());
}

void setAttribute(hid_t loc, const std::string& name, const std::vector<int>& values) {
  writeAttribute(loc, name, H5T_NATIVE_INT, {values.size()}, values.data());
}

void setAttribute(hid_t loc, const std::string& name, double value) {
  writeAttribute(loc, name, H5T_NATIVE_DOUBLE, {}, &value);
}

void setAttribute(hid_t loc, const std::string& name, std::uint64_t value) {
  writeAttribute(loc, name, H5T_NATIVE_UINT64, {}, &value);
}

void setReferenceAttribute(hid_t loc, const std::string& name, hid_t file,
                           const std::string& target) {
  hobj_ref_t ref;
  check(H5Rcreate(&ref, file, target.c_str(), H5R_OBJECT, -1), "reference to " + target);
  writeAttribute(loc, name, H5T_STD_REF_OBJ, {}, &ref);
}

std::string stringAttribute(hid_t loc, const std::string& name) {
  Handle attr(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose, "attribute " + name);
  Handle type(H5Aget_type(attr), H5Tclose, "type of attribute " + name);
  if (H5Tget_class(type) != H5T_STRING)
    throw std::runtime_error(fmt::format("HDF5 attribute {}: not a string", name));
  checkFits(attr, static_cast<double>(H5Tget_size(type)), false, "attribute " + name);
  std::vector<char> buffer(H5Tget_size(type) + 1, '\0');
  Handle memType = stringType(buffer.size());
  check(H5Aread(attr, memType, buffer.data()), "read attribute " + name);
  return std::string(buffer.data());
}

long integerAttribute(hid_t loc, const std::string& name) {
  Handle attr(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose, "attribute " + name);
  Handle space(H5Aget_space(attr), H5Sclose, "dataspace of attribute " + name);
  Handle type(H5Aget_type(attr), H5Tclose, "type of attribute " + name);
  if (H5Tget_class(type) != H5T_INTEGER || H5Sget_simple_extent_npoints(space) < 1)
    throw std::runtime_error(fmt::format("HDF5 attribute {}: not an integer", name));
  std::vector<long> values(static_cast<size_t>(H5Sget_simple_extent_npoints(space)));
  check(H5Aread(attr, H5T_NATIVE_LONG, values.data()), "read attribute " + name);
  return values[0];
}

std::optional<std::uint64_t> uint64Attribute(hid_t loc, const std::string& name) {
  if (H5Aexists(loc, name.c_str()) <= 0) return std::nullopt;
  Handle attr(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose, "attribute " + name);
  Handle space(H5Aget_space(attr), H5Sclose, "dataspace of attribute " + name);
  Handle type(H5Aget_type(attr), H5Tclose, "type of attribute " + name);
  if (H5Tget_class(type) != H5T_INTEGER || H5Sget_simple_extent_npoints(space) != 1)
    throw std::runtime_error(fmt::format("HDF5 attribute {}: not one integer", name));
  std::uint64_t value = 0;
  check(H5Aread(attr, H5T_NATIVE_UINT64, &value), "read attribute " + name);
  return value;
}

FrameDataset::FrameDataset(hid_t loc, const std::string& name, hid_t type,
                           const std::vector<hsize_t>& cells, bool growCells, double fill)
    : name_(name) {
  dims_ = {0};
  dims_.insert(dims_.end(), cells.begin(), cells.end());
  std::vector<hsize_t> maxDims = dims_, chunk = dims_;
  maxDims[0] = H5S_UNLIMITED;
  chunk[0] = 1;
  if (growCells) {
    maxDims[1] = H5S_UNLIMITED;
    chunk[1] = std::max<hsize_t>(chunk[1], 256);
  }
  // Small frames (scalars, 3×3 tensors) share chunks of many frames.
  hsize_t cellCount = 1;
  for (size_t d = 1; d < chunk.size(); ++d) cellCount *= chunk[d];
  if (!growCells && cellCount < 4096) chunk[0] = 4096 / cellCount;
  Handle space(H5Screate_simple(static_cast<int>(dims_.size()), dims_.data(), maxDims.data()),
               H5Sclose, "dataspace of " + name);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "dataset properties");
  check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), "chunk " + name);
  check(H5Pset_deflate(dcpl, 4), "deflate " + name);
  check(H5Pset_fill_value(dcpl, H5T_NATIVE_DOUBLE, &fill), "fill value of " + name);
  set_ = Handle(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
                H5Dclose, "new dataset " + name);
}

FrameDataset::FrameDataset(hid_t loc, const std::string& name) : name_(name) {
  set_ = Handle(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose, "dataset " + name);
  dims_ = shapeOf(set_, name);
}

template <class T>
void FrameDataset::append(const std::vector<T>& data, hsize_t rows) {
  std::vector<hsize_t> extent = dims_, start(dims_.size(), 0), count = dims_;
  extent[0] += 1;
  if (extent.size() > 1 && rows > extent[1]) extent[1] = std::max(rows, 2 * extent[1]);
  check(H5Dset_extent(set_, extent.data()), "grow " + name_);
  dims_ = extent;
  start[0] = extent[0] - 1;
  count[0] = 1;
  if (count.size() > 1) count[1] = rows;
  hsize_t n = 1;
  for (hsize_t c : count) n *= c;
  if (n != data.size())
    throw std::logic_error(
        fmt::format("HDF5 {}: {} values for a frame of {}", name_, data.size(), n));
  if (n == 0) return;
  Handle file(H5Dget_space(set_), H5Sclose, "dataspace of " + name_);
  check(H5Sselect_hyperslab(file, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
        "select frame of " + name_);
  Handle memory = dataspace(count);
  check(H5Dwrite(set_, typeOf<T>(), memory, file, H5P_DEFAULT, data.data()), "write " + name_);
}

void FrameDataset::truncate(hsize_t frames) {
  if (frames > dims_[0])
    throw std::runtime_error(fmt::format("HDF5 {}: holds {} frames, fewer than the {} expected",
                                         name_, dims_[0], frames));
  dims_[0] = frames;
  check(H5Dset_extent(set_, dims_.data()), "truncate " + name_);
}

SHEARJAM_H5_INSTANTIATE(double)
SHEARJAM_H5_INSTANTIATE(int)
SHEARJAM_H5_INSTANTIATE(long)
template void writeArray<unsigned char>(hid_t, const std::string&,
                                        const std::vector<unsigned char>&,
                                        const std::vector<hsize_t>&, bool);
template std::vector<unsigned char> readArray<unsigned char>(hid_t, const std::string&,
                                                             std::vector<hsize_t>*);

}  // namespace shearjam::h5
