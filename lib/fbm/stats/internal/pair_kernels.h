#pragma once
// The inner loops of the pairwise ranges (pairwise_ranges.cc) over a block of frames, in
// structure-of-arrays form so that they vectorise: exact values in double, and the float filter
// that decides which frames need them; compiled for AVX2 as well as the baseline (chosen at run
// time), without contraction into FMA, so that every exact value is bit-identical to the scalar
// formulas of eqs. (1)-(3) on any CPU.

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace fbm::internal {

// One marker over a block of frames: positions, the gradient P(f) - P(f - lag) and its norm,
// NaN where the marker is missing at f or f - lag, or the gradient has zero length (then the
// cosine is undefined: NaN keeps such frames out of D^c). Beside them, in float for the
// filter, the positions (NaN where missing), the unit gradient and the norm, and whether the
// gradient is usable (decided in double).
struct MarkerBlock {
  double *x, *y, *z, *gx, *gy, *gz, *norm;
  float *fx, *fy, *fz, *fux, *fuy, *fuz, *fnorm;
  std::uint8_t* gradient_ok;
};
constexpr int kMarkerBlockDoubles = 7;
constexpr int kMarkerBlockFloats = 7;
constexpr int kMarkerBlockBytes = 1;

// Whether each frame of one marker (xyz: 3 floats per frame, n frames, NaN where missing) has a
// position and a gradient (P(f) - P(f - lag) defined and not of zero length, decided on the
// floats exactly as the double norm of FillMarkerBlock is > 0: the difference of two floats in
// double is 0 only when they are equal, and its square cannot underflow): bit f % 64 of word
// f / 64 of `position` and `gradient`, which hold (n + 63) / 64 words (bits past n are 0). A
// pair's count of frames where both are known is then the popcount of the AND of its words.
void FillValidityBits(const float* xyz, std::size_t n, std::size_t lag, std::uint64_t* position, std::uint64_t* gradient);

// The number of bits set in both a[w] and b[w] over words w in [first_word, end_word): a pair's
// count of frames where both markers are known (FillValidityBits' words). Compiled with the
// POPCNT instruction where the CPU has it (the baseline's std::popcount is a library call).
std::size_t CountCommonBits(const std::uint64_t* a, const std::uint64_t* b, std::size_t first_word, std::size_t end_word);

// Fills the double arrays of `out` for frames first, first + stride, ... (count of them) of one
// marker (xyz: 3 floats per frame, NaN where missing); `out` arrays hold `count` values. Without
// `gradients` only the positions are filled.
void FillMarkerBlock(const float* xyz, std::size_t first, std::size_t count, std::size_t stride, std::size_t lag,
                     const MarkerBlock& out, bool gradients = true);
// Fills the float arrays and the gradient's usability bytes of `out` for frames
// [first, first + count); without `gradients` the positions only.
void FillFilterBlock(const float* xyz, std::size_t first, std::size_t count, std::size_t lag, const MarkerBlock& out,
                     bool gradients = true);

// The exact values of PairBlockValues at frame f of markers with positions pa and pb (the
// same operations, so the same doubles); ExactCoherence needs f >= lag.
// Inline: they run once per flagged frame. A file that includes this header is compiled
// without FMA contraction (lib/CMakeLists.txt), as the kernels are.
inline double ExactSquaredDistance(const float* pa, const float* pb, std::size_t f) {
  const double dx = double{pa[3 * f]} - pb[3 * f], dy = double{pa[3 * f + 1]} - pb[3 * f + 1], dz = double{pa[3 * f + 2]} - pb[3 * f + 2];
  return dx * dx + dy * dy + dz * dz;
}

inline double ExactCoherence(const float* pa, const float* pb, std::size_t f, std::size_t lag, bool sum_denominator) {
  const std::size_t b = 3 * (f - lag);
  const double ax = double{pa[3 * f]} - pa[b], ay = double{pa[3 * f + 1]} - pa[b + 1], az = double{pa[3 * f + 2]} - pa[b + 2];
  const double bx = double{pb[3 * f]} - pb[b], by = double{pb[3 * f + 1]} - pb[b + 1], bz = double{pb[3 * f + 2]} - pb[b + 2];
  const double na = std::sqrt(ax * ax + ay * ay + az * az), nb = std::sqrt(bx * bx + by * by + bz * bz);
  const double dot = ax * bx + ay * by + az * bz;
  const double cosine = sum_denominator ? dot / (na + nb) : dot / (na * nb);
  return 0.5 * (na + nb) * (1.0 - cosine);
}


// The float filter of the streaming tails. A frame whose exact squared distance e satisfies
// low <= e <= high, or whose exact D^c does, can change no kept order statistic of its tail;
// the filter computes both in float (from the float positions, and the unit gradients, with no
// division) and flags every frame where the float value does not prove it, with a margin
// that bounds the float error: relative 1e-6 for e (about 17 float roundings; the float
// computation has at most 5), absolute 1.5e-6 (|dA| + |dB|) for D^c with the product
// denominator (its float error is below 5.1e-7 (|dA| + |dB|): the unit gradients are within
// 2^-24 per component, the cosine within 3e-7, 1 - cos and the sum within 1.2e-7 relative) and
// 1.5e-6 (|dA| + |dB| + |dA| |dB|) with the sum (below 1.2e-7 (|dA| + |dB|) + 3e-7 |dA| |dB|).
// Frames where a value is undefined are never flagged (a missing position makes the float e
// NaN, which fails both comparisons; D^c is masked by the usability bytes); the counts of
// defined values come from FillValidityBits. The flags are bits: frame i is bit i % 64 of word
// i / 64 ((count + 63) / 64 words, the bits past count 0), so that a caller finds the few flagged
// frames by counting trailing zeros. A null `coherence_flags` skips D^c.
// The float nearest above (below) x, so that float bounds never widen a double interval (x may
// be infinite or beyond float range).
float FloatAbove(double x);
float FloatBelow(double x);

struct FilterBounds {
  double distance_low, distance_high;    // the tail thresholds of e (squared distance)
  double coherence_low, coherence_high;  // of D^c
};
// The float thresholds the filter compares with: each the float nearest inside its double bound,
// the distance ones moved inside by the relative margin. A caller keeps them while its tails'
// thresholds stay the same (they change only when a tail compacts), instead of converting them
// for every block.
struct FloatBounds {
  float distance_low, distance_high, coherence_low, coherence_high;
};
FloatBounds ToFloatBounds(const FilterBounds& bounds);
void PairBlockFlags(const MarkerBlock& a, const MarkerBlock& b, std::size_t count, bool sum_denominator, const FloatBounds& bounds,
                    std::uint64_t* distance_flags, std::uint64_t* coherence_flags);
// PairBlockFlags takes an AVX2 path where the CPU has it (comparisons turned into bits by
// movemask); this is the path without it (bytes packed into bits), for the tests to compare.
void PortablePairBlockFlags(const MarkerBlock& a, const MarkerBlock& b, std::size_t count, bool sum_denominator,
                            const FloatBounds& bounds, std::uint64_t* distance_flags, std::uint64_t* coherence_flags);

// For each frame of the block: the squared distance |P_A - P_B|^2 (eq. 1 before the root;
// NaN where either is missing) and D^c (eq. 3; NaN where either gradient is undefined), with
// the cosine's denominator |dA| |dB| or, as printed in the paper, |dA| + |dB|; a null
// `coherence` skips D^c.
void PairBlockValues(const MarkerBlock& a, const MarkerBlock& b, std::size_t count, bool sum_denominator,
                     double* squared_distance, double* coherence);

}  // namespace fbm::internal
