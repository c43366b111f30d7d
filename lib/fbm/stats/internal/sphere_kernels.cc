#include "fbm/stats/internal/sphere_kernels.h"

#include <cmath>
#include <cstring>

namespace fbm::internal {

[[gnu::target_clones("avx2", "default")]] void SphereStepSums(const double* __restrict x, const double* __restrict y,
                                                              const double* __restrict z, std::size_t n, double cx,
                                                              double cy, double cz, double r, double* __restrict sums) {
  // Four running sums per quantity (GCC vector extensions), added up at the end, then the points
  // left over one by one.
  typedef double V4 __attribute__((vector_size(32)));
  const V4 vcx = {cx, cx, cx, cx}, vcy = {cy, cy, cy, cy}, vcz = {cz, cz, cz, cz}, vr = {r, r, r, r};
  const V4 zero = {0, 0, 0, 0}, one = {1, 1, 1, 1};
  V4 acc[kSphereStepSums];
  for (V4& a : acc) a = zero;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    V4 px, py, pz;
    std::memcpy(&px, x + i, sizeof px);
    std::memcpy(&py, y + i, sizeof py);
    std::memcpy(&pz, z + i, sizeof pz);
    V4 ux = vcx - px, uy = vcy - py, uz = vcz - pz;
    const V4 d2 = (ux * ux + uy * uy) + uz * uz;
    V4 d;
    for (int l = 0; l < 4; ++l) d[l] = std::sqrt(d2[l]);  // vsqrtpd (-fno-math-errno)
    const V4 inv = d > zero ? one / d : zero;  // a point at the centre has no direction
    ux *= inv, uy *= inv, uz *= inv;
    const V4 e = d - vr;
    acc[0] += ux * ux, acc[1] += uy * uy, acc[2] += uz * uz;
    acc[3] += ux * uy, acc[4] += ux * uz, acc[5] += uy * uz;
    acc[6] += ux, acc[7] += uy, acc[8] += uz;
    acc[9] += ux * e, acc[10] += uy * e, acc[11] += uz * e;
    acc[12] += e;
  }
  for (int k = 0; k < kSphereStepSums; ++k) sums[k] = (acc[k][0] + acc[k][1]) + (acc[k][2] + acc[k][3]);
  for (; i < n; ++i) {
    double ux = cx - x[i], uy = cy - y[i], uz = cz - z[i];
    const double d = std::sqrt((ux * ux + uy * uy) + uz * uz);
    const double inv = d > 0 ? 1.0 / d : 0.0;
    ux *= inv, uy *= inv, uz *= inv;
    const double e = d - r;
    const double terms[kSphereStepSums] = {ux * ux, uy * uy, uz * uz, ux * uy, ux * uz, uy * uz, ux,
                                           uy,      uz,      ux * e,  uy * e,  uz * e,  e};
    for (int k = 0; k < kSphereStepSums; ++k) sums[k] += terms[k];
  }
}

}  // namespace fbm::internal
