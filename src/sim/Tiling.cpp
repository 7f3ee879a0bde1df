#include "sim/Tiling.hpp"

#include <cmath>
#include <stdexcept>

namespace shearjam {

SimulationState tiled(const SimulationState& s, int k) {
  if (k < 1) throw std::invalid_argument("tiled: k must be at least 1");
  if (k == 1) return s;  // as it is: list and springs kept
  const int N = s.particles(), copies = k * k * k;
  SimulationState t = s;
  t.box.Lx = k * s.box.Lx, t.box.Ly = k * s.box.Ly, t.box.Lz = k * s.box.Lz;
  t.box.offset = std::fmod(k * s.box.offset, t.box.Lx);
  t.needBuild = 1;
  t.offsets.clear(), t.neighbors.clear(), t.xi.clear(), t.psi.clear(), t.flags.clear();
  t.x.resize(3 * static_cast<size_t>(N) * copies);
  t.radius.resize(static_cast<size_t>(N) * copies);
  t.W.resize(6 * static_cast<size_t>(N) * copies);
  // Column-major per-particle arrays (parts: 6N × columns, displacement: N × 3).
  const int partColumns = N > 0 ? static_cast<int>(s.parts.size() / (6 * static_cast<size_t>(N))) : 0;
  t.parts.resize(s.parts.size() * copies);
  t.displacement.resize(s.displacement.size() * copies);
  const size_t M = static_cast<size_t>(N) * copies;
  for (int c = 0; c < k; ++c)
    for (int b = 0; b < k; ++b)
      for (int a = 0; a < k; ++a) {
        const size_t base = static_cast<size_t>(N) * (a + k * (b + k * c));
        for (int i = 0; i < N; ++i) {
          const size_t j = base + i;
          Vec3 r{s.x[3 * i] + a * s.box.Lx + b * s.box.offset, s.x[3 * i + 1] + b * s.box.Ly,
                 s.x[3 * i + 2] + c * s.box.Lz};
          r = t.box.wrap(r);
          t.x[3 * j] = r.x, t.x[3 * j + 1] = r.y, t.x[3 * j + 2] = r.z;
          t.radius[j] = s.radius[i];
          for (int q = 0; q < 6; ++q) t.W[6 * j + q] = s.W[6 * i + q];
          for (int col = 0; col < partColumns; ++col)
            for (int q = 0; q < 6; ++q)
              t.parts[col * 6 * M + 6 * j + q] = s.parts[col * 6 * static_cast<size_t>(N) + 6 * i + q];
          if (!s.displacement.empty())
            for (int d = 0; d < 3; ++d)
              t.displacement[d * M + j] = s.displacement[d * static_cast<size_t>(N) + i];
        }
      }
  return t;
}

}  // namespace shearjam
