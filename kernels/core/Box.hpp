// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Box.hpp
/// The Lees–Edwards sheared periodic box: flow x, gradient y, vorticity z, u∞ = γ̇ y e_x.
/// The periodic image above the box (y + Ly) is shifted by +offset in x, offset = γ Ly mod Lx,
/// and moves with +γ̇ Ly e_x relative to the primary cell.
#include "core/Vec3.hpp"

namespace shearjam {

struct Box {
  double Lx = 1, Ly = 1, Lz = 1;
  double offset = 0;  ///< Lees–Edwards x shift of the upper image, kept in [0, Lx)

  KOKKOS_INLINE_FUNCTION double volume() const { return Lx * Ly * Lz; }

  /// Minimum-image separation r_i − r_j (y first: crossing y shifts x by the offset).
  KOKKOS_INLINE_FUNCTION Vec3 separation(const Vec3& ri, const Vec3& rj) const {
    Vec3 d = ri - rj;
    if (d.y > 0.5 * Ly) {  // j's upper image is nearer
      d.y -= Ly;
      d.x -= offset;
    } else if (d.y < -0.5 * Ly) {
      d.y += Ly;
      d.x += offset;
    }
    d.x -= Lx * math::floor(d.x / Lx + 0.5);
    d.z -= Lz * math::floor(d.z / Lz + 0.5);
    return d;
  }

  /// Brings a position back into [0,Lx)×[0,Ly)×[0,Lz); crossing y shifts x by ∓offset.
  KOKKOS_INLINE_FUNCTION Vec3 wrap(Vec3 r) const {
    const double ny = math::floor(r.y / Ly);
    r.y -= ny * Ly;
    r.x -= ny * offset;
    r.x -= Lx * math::floor(r.x / Lx);
    r.z -= Lz * math::floor(r.z / Lz);
    // Round-off can leave a coordinate a hair below 0 (r/L rounded up to n: 1.4 in Ly = 0.02 gives
    // -2e-16) or exactly at L: fold it back.
    if (r.x < 0) r.x += Lx;
    if (r.y < 0) r.y += Ly;
    if (r.z < 0) r.z += Lz;
    if (r.x >= Lx) r.x -= Lx;
    if (r.y >= Ly) r.y -= Ly;
    if (r.z >= Lz) r.z -= Lz;
    return r;
  }

  /// Sets the x shift of the upper image to `shift` modulo Lx, in [0, Lx).
  KOKKOS_INLINE_FUNCTION void setOffset(double shift) {
    offset = shift - Lx * math::floor(shift / Lx);
    // Round-off can leave it a hair below 0 or at Lx itself (-1e-44 mod 10 is 10): fold it back.
    if (offset < 0) offset += Lx;
    if (offset >= Lx) offset -= Lx;
  }

  /// Advances the strain-dependent offset by Δγ (kept modulo Lx for strains far past 1).
  KOKKOS_INLINE_FUNCTION void shear(double dStrain) { setOffset(offset + dStrain * Ly); }
};

}  // namespace shearjam
