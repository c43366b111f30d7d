#pragma once
// The inner loop of the concentric-sphere fit's Gauss-Newton steps (sphere_fit.cc): one pass over
// a marker's points for all the sums of its normal equations, four points at a time, compiled for
// AVX2 as well as the baseline (chosen at run time) and without contraction into FMA, so that the
// values are the same on every CPU.

#include <cstddef>

namespace fbm::internal {

// The sums of one marker's points (x, y, z)[0, n) for a step from centre (cx, cy, cz) and radius
// r: with d = |p - c|, u = (c - p) / d (0 where d = 0) and e = d - r, into sums[0..12]:
// u_x^2, u_y^2, u_z^2, u_x u_y, u_x u_z, u_y u_z, u_x, u_y, u_z, u_x e, u_y e, u_z e, e.
constexpr int kSphereStepSums = 13;
void SphereStepSums(const double* x, const double* y, const double* z, std::size_t n, double cx, double cy, double cz,
                    double r, double* sums);

}  // namespace fbm::internal
