// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Hdf5.hpp
/// A thin RAII layer over the HDF5 C API (HighFive is not in Debian 12): handles that close
/// themselves, whole-array datasets, attributes, and datasets that grow by frames along their
/// first dimension (chunked, deflate-compressed). Every failure throws with the object's name.
#include <hdf5.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace shearjam::h5 {

/// An HDF5 identifier closed by the function it was opened with.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what);
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle() { reset(); }
  hid_t id() const { return id_; }
  operator hid_t() const { return id_; }  // NOLINT: handles pass where hid_t is expected
  void reset();

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

enum class Mode { Create, ReadWrite, Read };

/// Opens or creates (truncating) a file; the error names the path. `userBlock` (Create only, 0
/// or a power of two ≥ 512): bytes at the start that HDF5 leaves to the caller.
Handle openFile(const std::string& path, Mode mode, std::size_t userBlock = 0);
/// Creates the group at `path` with any missing parents.
Handle createGroup(hid_t loc, const std::string& path);
Handle openGroup(hid_t loc, const std::string& path);
Handle openDataset(hid_t loc, const std::string& path);
bool exists(hid_t loc, const std::string& path);
/// The names of a group's members (datasets and groups), in name order.
std::vector<std::string> memberNames(hid_t group);

/// The HDF5 type of T (double, float, int, long, unsigned char).
template <class T>
hid_t typeOf();

/// A whole array written at once (shape `dims`, row-major); compressed when `compress`.
template <class T>
void writeArray(hid_t loc, const std::string& name, const std::vector<T>& data,
                const std::vector<hsize_t>& dims, bool compress = false);
/// Reads a whole array; `dims` (if given) receives its shape.
template <class T>
std::vector<T> readArray(hid_t loc, const std::string& name, std::vector<hsize_t>* dims = nullptr);

template <class T>
void writeScalar(hid_t loc, const std::string& name, T value) {
  writeArray<T>(loc, name, {value}, {});
}
template <class T>
T readScalar(hid_t loc, const std::string& name);

void setAttribute(hid_t loc, const std::string& name, const std::string& value);
void setAttribute(hid_t loc, const std::string& name, const std::vector<std::string>& values);
void setAttribute(hid_t loc, const std::string& name, const std::vector<int>& values);
void setAttribute(hid_t loc, const std::string& name, double value);
void setAttribute(hid_t loc, const std::string& name, std::uint64_t value);
/// An object-reference attribute pointing at `target` (H5MD's particles_group).
void setReferenceAttribute(hid_t loc, const std::string& name, hid_t file,
                           const std::string& target);
std::string stringAttribute(hid_t loc, const std::string& name);
/// The first value of an integer attribute.
long integerAttribute(hid_t loc, const std::string& name);
/// An unsigned 64-bit attribute, or nothing when `loc` has no attribute of that name.
std::optional<std::uint64_t> uint64Attribute(hid_t loc, const std::string& name);

/// A dataset of frames: shape (frames, cells...), unlimited along frames and, if `growCells`,
/// along the first cell dimension (for per-frame lists such as contacts), filled with `fill`.
class FrameDataset {
 public:
  FrameDataset() = default;
  /// Creates it with zero frames.
  FrameDataset(hid_t loc, const std::string& name, hid_t type, const std::vector<hsize_t>& cells,
               bool growCells, double fill);
  /// Opens an existing one.
  FrameDataset(hid_t loc, const std::string& name);
  hsize_t frames() const { return dims_.empty() ? 0 : dims_[0]; }
  const std::vector<hsize_t>& dims() const { return dims_; }
  /// Writes frame `frames()`; `rows` (≤ any capacity, grown as needed) rows of the first cell
  /// dimension when growCells, the whole frame otherwise.
  template <class T>
  void append(const std::vector<T>& data, hsize_t rows);
  template <class T>
  void append(const std::vector<T>& data) {
    append(data, dims_.size() > 1 ? dims_[1] : 1);
  }
  /// Drops every frame from `frames` on (restart: frames written after the checkpoint).
  void truncate(hsize_t frames);

 private:
  Handle set_;
  std::vector<hsize_t> dims_;
  std::string name_;
};

}  // namespace shearjam::h5
