#include "fbm/stats/internal/pair_kernels.h"

#include <cmath>

namespace fbm::internal {

[[gnu::target_clones("avx2", "default")]] void FillMarkerBlock(const float* p, std::size_t first, std::size_t count,
                                                                           std::size_t stride, std::size_t lag,
                                                                           const MarkerBlock& out) {
  const double nan = NAN;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t f = first + i * stride;
    out.x[i] = p[3 * f];
    out.y[i] = p[3 * f + 1];
    out.z[i] = p[3 * f + 2];
  }
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t f = first + i * stride;
    if (f < lag) {  // the first `lag` frames of the capture have no gradient
      out.gx[i] = out.gy[i] = out.gz[i] = out.norm[i] = nan;
      continue;
    }
    const std::size_t b = 3 * (f - lag);
    const double dx = double{p[3 * f]} - p[b], dy = double{p[3 * f + 1]} - p[b + 1], dz = double{p[3 * f + 2]} - p[b + 2];
    const double norm = std::sqrt(dx * dx + dy * dy + dz * dz);
    out.gx[i] = dx;
    out.gy[i] = dy;
    out.gz[i] = dz;
    out.norm[i] = norm == 0 ? nan : norm;
  }
}

[[gnu::target_clones("avx2", "default")]] void PairBlockValues(const MarkerBlock& a, const MarkerBlock& b, std::size_t count,
                                                                           bool sum_denominator, double* squared_distance,
                                                                           double* coherence) {
  const double *ax = a.x, *ay = a.y, *az = a.z, *bx = b.x, *by = b.y, *bz = b.z;
  for (std::size_t i = 0; i < count; ++i) {
    const double dx = ax[i] - bx[i], dy = ay[i] - by[i], dz = az[i] - bz[i];
    squared_distance[i] = dx * dx + dy * dy + dz * dz;
  }
  const double *agx = a.gx, *agy = a.gy, *agz = a.gz, *an = a.norm, *bgx = b.gx, *bgy = b.gy, *bgz = b.gz, *bn = b.norm;
  if (sum_denominator) {
    for (std::size_t i = 0; i < count; ++i) {
      const double dot = agx[i] * bgx[i] + agy[i] * bgy[i] + agz[i] * bgz[i];
      const double cosine = dot / (an[i] + bn[i]);
      coherence[i] = 0.5 * (an[i] + bn[i]) * (1.0 - cosine);
    }
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      const double dot = agx[i] * bgx[i] + agy[i] * bgy[i] + agz[i] * bgz[i];
      const double cosine = dot / (an[i] * bn[i]);
      coherence[i] = 0.5 * (an[i] + bn[i]) * (1.0 - cosine);
    }
  }
}

}  // namespace fbm::internal
