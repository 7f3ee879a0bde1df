// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file CheckedGroup.hpp
/// An HDF5 group of checkpoint datasets, each written with the digest of its values and checked
/// against it when read (formats 2 and later; format 1 has none).
#include <fmt/format.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "io/Digest.hpp"
#include "io/Hdf5.hpp"

namespace shearjam {

inline constexpr const char* kChecksum = "fnv1a64";

inline std::vector<hsize_t> dims1(std::size_t n) {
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
  const std::string& path() const { return path_; }
  std::vector<std::string> members() const { return h5::memberNames(group_); }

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

}  // namespace shearjam
