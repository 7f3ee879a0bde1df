// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Vec3.hpp
/// A 3-vector of doubles for device code (plain data, no allocation).
#include <Kokkos_Core.hpp>

#include "KokkosCompat.hpp"

namespace shearjam {

struct Vec3 {
  double x = 0, y = 0, z = 0;

  KOKKOS_INLINE_FUNCTION Vec3() = default;
  KOKKOS_INLINE_FUNCTION constexpr Vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}

  KOKKOS_INLINE_FUNCTION Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  KOKKOS_INLINE_FUNCTION Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  KOKKOS_INLINE_FUNCTION Vec3 operator-() const { return {-x, -y, -z}; }
  KOKKOS_INLINE_FUNCTION Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
  KOKKOS_INLINE_FUNCTION Vec3& operator+=(const Vec3& o) {
    x += o.x, y += o.y, z += o.z;
    return *this;
  }
  KOKKOS_INLINE_FUNCTION Vec3& operator-=(const Vec3& o) {
    x -= o.x, y -= o.y, z -= o.z;
    return *this;
  }
};

KOKKOS_INLINE_FUNCTION Vec3 operator*(double s, const Vec3& v) {
  return v * s;
}
KOKKOS_INLINE_FUNCTION double dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
KOKKOS_INLINE_FUNCTION Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
KOKKOS_INLINE_FUNCTION double norm(const Vec3& a) {
  return math::sqrt(dot(a, a));
}
/// Component of v normal to the unit vector n: (I − nn)·v.
KOKKOS_INLINE_FUNCTION Vec3 tangential(const Vec3& v, const Vec3& n) {
  return v - dot(v, n) * n;
}

/// Symmetric 3×3 tensor (xx, yy, zz, xy, xz, yz), the unit of every stress in the code.
struct Sym3 {
  double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;

  KOKKOS_INLINE_FUNCTION Sym3& operator+=(const Sym3& o) {
    xx += o.xx, yy += o.yy, zz += o.zz, xy += o.xy, xz += o.xz, yz += o.yz;
    return *this;
  }
  KOKKOS_INLINE_FUNCTION Sym3 operator*(double s) const {
    return {xx * s, yy * s, zz * s, xy * s, xz * s, yz * s};
  }
};

/// s[0..5] += t in Sym3's component order (the reductions' arrays).
KOKKOS_INLINE_FUNCTION void addTo(double* s, const Sym3& t) {
  s[0] += t.xx, s[1] += t.yy, s[2] += t.zz, s[3] += t.xy, s[4] += t.xz, s[5] += t.yz;
}

/// Sym3's components in the order every output lists them.
inline constexpr const char* kSym3Components[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};

/// sym(a ⊗ b) = (a b + b a)/2.
KOKKOS_INLINE_FUNCTION Sym3 symOuter(const Vec3& a, const Vec3& b) {
  return {a.x * b.x,
          a.y * b.y,
          a.z * b.z,
          0.5 * (a.x * b.y + a.y * b.x),
          0.5 * (a.x * b.z + a.z * b.x),
          0.5 * (a.y * b.z + a.z * b.y)};
}

}  // namespace shearjam
