#include "sim/Statistics.hpp"

#include <cmath>

namespace shearjam {

MeanError blockAverage(const std::vector<double>& v, const std::vector<double>& w) {
  MeanError r;
  r.samples = static_cast<int>(v.size());
  if (v.empty()) return r;
  double sw = 0, swv = 0;
  for (std::size_t i = 0; i < v.size(); ++i) sw += w[i], swv += w[i] * v[i];
  r.mean = swv / sw;
  // Merge neighbors pairwise; the error estimate grows until blocks are uncorrelated.
  std::vector<double> bv = v, bw = w;
  for (int size = 1; bv.size() >= 4; size *= 2) {
    const std::size_t n = bv.size();
    double s2 = 0, wsum = 0;
    for (std::size_t i = 0; i < n; ++i) s2 += bw[i] * (bv[i] - r.mean) * (bv[i] - r.mean), wsum += bw[i];
    const double err = std::sqrt(s2 / wsum / (n - 1));  // weighted variance / (n − 1)
    if (err >= r.error) r.error = err, r.blockSize = size;
    std::vector<double> nv, nw;
    for (std::size_t i = 0; i + 1 < n; i += 2) {
      const double ww = bw[i] + bw[i + 1];
      nv.push_back((bw[i] * bv[i] + bw[i + 1] * bv[i + 1]) / ww);
      nw.push_back(ww);
    }
    bv.swap(nv);
    bw.swap(nw);
  }
  return r;
}

}  // namespace shearjam
