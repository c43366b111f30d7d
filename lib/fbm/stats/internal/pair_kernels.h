#pragma once
// The inner loops of the pairwise ranges (pairwise_ranges.cc) over a block of frames, in
// structure-of-arrays double form so that they vectorise; compiled for AVX2 as well as the
// baseline (chosen at run time), without contraction into FMA, so that every value is
// bit-identical to the scalar formulas of eqs. (1)-(3) on any CPU.

#include <cstddef>

namespace fbm::internal {

// One marker over a block of frames: positions, the gradient P(f) - P(f - lag) and its norm,
// NaN where the marker is missing at f or f - lag, or the gradient has zero length (then the
// cosine is undefined: NaN keeps such frames out of D^c).
struct MarkerBlock {
  double *x, *y, *z, *gx, *gy, *gz, *norm;
};
constexpr int kMarkerBlockArrays = 7;

// Fills `out` for frames first, first + stride, ... (count of them) of one marker (xyz: 3
// floats per frame, NaN where missing); `out` arrays hold `count` values.
void FillMarkerBlock(const float* xyz, std::size_t first, std::size_t count, std::size_t stride, std::size_t lag,
                     const MarkerBlock& out);

// For each frame of the block: the squared distance |P_A - P_B|^2 (eq. 1 before the root;
// NaN where either is missing) and D^c (eq. 3; NaN where either gradient is undefined), with
// the cosine's denominator |dA| |dB| or, as printed in the paper, |dA| + |dB|.
void PairBlockValues(const MarkerBlock& a, const MarkerBlock& b, std::size_t count, bool sum_denominator,
                     double* squared_distance, double* coherence);

}  // namespace fbm::internal
