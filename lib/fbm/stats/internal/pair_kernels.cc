#include "fbm/stats/internal/pair_kernels.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace fbm::internal {

[[gnu::target_clones("avx2", "default")]] void FillMarkerBlock(const float* p, std::size_t first, std::size_t count,
                                                                           std::size_t stride, std::size_t lag,
                                                                           const MarkerBlock& out, bool gradients) {
  const double nan = NAN;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t f = first + i * stride;
    out.x[i] = p[3 * f];
    out.y[i] = p[3 * f + 1];
    out.z[i] = p[3 * f + 2];
  }
  if (!gradients) return;
  // The first `lag` frames of the capture have no gradient.
  std::size_t head = 0;
  while (head < count && first + head * stride < lag) ++head;
  for (std::size_t i = 0; i < head; ++i) out.gx[i] = out.gy[i] = out.gz[i] = out.norm[i] = nan;
  for (std::size_t i = head; i < count; ++i) {
    const std::size_t f = first + i * stride;
    const std::size_t b = 3 * (f - lag);
    const double dx = double{p[3 * f]} - p[b], dy = double{p[3 * f + 1]} - p[b + 1], dz = double{p[3 * f + 2]} - p[b + 2];
    const double norm = std::sqrt(dx * dx + dy * dy + dz * dz);
    out.gx[i] = dx;
    out.gy[i] = dy;
    out.gz[i] = dz;
    out.norm[i] = norm == 0 ? nan : norm;
  }
}

[[gnu::target_clones("avx2", "default")]] void FillFilterBlock(const float* p, std::size_t first, std::size_t count, std::size_t lag,
                                                                 const MarkerBlock& out, bool gradients) {
  const float nan = NAN;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t f = first + i;
    out.fx[i] = p[3 * f];
    out.fy[i] = p[3 * f + 1];
    out.fz[i] = p[3 * f + 2];
  }
  if (!gradients) return;
  std::size_t head = 0;
  while (head < count && first + head < lag) ++head;
  for (std::size_t i = 0; i < head; ++i) {
    out.fux[i] = out.fuy[i] = out.fuz[i] = out.fnorm[i] = nan;
    out.gradient_ok[i] = 0;
  }
  for (std::size_t i = head; i < count; ++i) {
    const std::size_t f = first + i, b = 3 * (f - lag);
    const double dx = double{p[3 * f]} - p[b], dy = double{p[3 * f + 1]} - p[b + 1], dz = double{p[3 * f + 2]} - p[b + 2];
    const double norm = std::sqrt(dx * dx + dy * dy + dz * dz);
    const bool ok = norm > 0;  // false for NaN (a gap) and for a zero-length gradient
    // In double: the unit gradient is within 2^-24 of exact once rounded to float.
    const double inverse = 1.0 / norm;
    out.gradient_ok[i] = ok;
    out.fux[i] = static_cast<float>(dx * inverse);
    out.fuy[i] = static_cast<float>(dy * inverse);
    out.fuz[i] = static_cast<float>(dz * inverse);
    out.fnorm[i] = static_cast<float>(norm);
  }
}

void FillValidityBits(const float* p, std::size_t n, std::size_t lag, std::uint64_t* position, std::uint64_t* gradient) {
  const std::size_t words = (n + 63) / 64;
  for (std::size_t w = 0; w < words; ++w) {
    std::uint64_t pw = 0, gw = 0;
    const std::size_t end = std::min(n, 64 * w + 64);
    for (std::size_t f = 64 * w; f < end; ++f) {
      const float x1 = p[3 * f], y1 = p[3 * f + 1], z1 = p[3 * f + 2];
      const std::uint64_t bit = std::uint64_t{1} << (f - 64 * w);
      if (x1 == x1) pw |= bit;  // a missing sample is NaN
      if (f < lag) continue;
      const std::size_t b = 3 * (f - lag);
      const float x0 = p[b], y0 = p[b + 1], z0 = p[b + 2];
      const bool defined = (x1 == x1) & (y1 == y1) & (z1 == z1) & (x0 == x0) & (y0 == y0) & (z0 == z0);
      if (defined & ((x1 != x0) | (y1 != y0) | (z1 != z0))) gw |= bit;
    }
    position[w] = pw;
    gradient[w] = gw;
  }
}

[[gnu::target_clones("popcnt", "default")]] std::size_t CountCommonBits(const std::uint64_t* a, const std::uint64_t* b,
                                                                          std::size_t first_word, std::size_t end_word) {
  std::size_t n = 0;
  for (std::size_t w = first_word; w < end_word; ++w) n += static_cast<std::size_t>(std::popcount(a[w] & b[w]));
  return n;
}

double ExactSquaredDistance(const float* pa, const float* pb, std::size_t f) {
  const double dx = double{pa[3 * f]} - pb[3 * f], dy = double{pa[3 * f + 1]} - pb[3 * f + 1], dz = double{pa[3 * f + 2]} - pb[3 * f + 2];
  return dx * dx + dy * dy + dz * dz;
}

double ExactCoherence(const float* pa, const float* pb, std::size_t f, std::size_t lag, bool sum_denominator) {
  const std::size_t b = 3 * (f - lag);
  const double ax = double{pa[3 * f]} - pa[b], ay = double{pa[3 * f + 1]} - pa[b + 1], az = double{pa[3 * f + 2]} - pa[b + 2];
  const double bx = double{pb[3 * f]} - pb[b], by = double{pb[3 * f + 1]} - pb[b + 1], bz = double{pb[3 * f + 2]} - pb[b + 2];
  const double na = std::sqrt(ax * ax + ay * ay + az * az), nb = std::sqrt(bx * bx + by * by + bz * bz);
  const double dot = ax * bx + ay * by + az * bz;
  const double cosine = sum_denominator ? dot / (na + nb) : dot / (na * nb);
  return 0.5 * (na + nb) * (1.0 - cosine);
}

namespace {

// The float nearest above (below) x: float bounds that never widen the double interval.
float FloatAbove(double x) {
  const float f = static_cast<float>(x);
  return static_cast<double>(f) >= x ? f : std::nextafter(f, INFINITY);
}
float FloatBelow(double x) {
  const float f = static_cast<float>(x);
  return static_cast<double>(f) <= x ? f : std::nextafter(f, -INFINITY);
}

// Flags of `count` frames as bits: bit i % 64 of words[i / 64] is flag(i) (0 or 1), the bits past
// count 0. Each 64 frames' flags are computed as bytes (a loop that vectorises) and packed by
// a multiplication: the byte b_j (0 or 1) of an 8-byte word times 0x0102040810204080 lands on
// bit 56 + j, and no two of the 64 partial products share a bit, so nothing carries.
template <typename Flag>
inline void FlagWords(std::size_t count, std::uint64_t* words, Flag flag) {
  static_assert(std::endian::native == std::endian::little, "byte j of a word is its j-th in memory");
  for (std::size_t first = 0; first < count; first += 64) {
    const std::size_t n = std::min<std::size_t>(64, count - first);
    alignas(32) std::uint8_t bytes[64] = {};
    if (n == 64) {
      for (std::size_t i = 0; i < 64; ++i) bytes[i] = flag(first + i);
    } else {
      for (std::size_t i = 0; i < n; ++i) bytes[i] = flag(first + i);
    }
    std::uint64_t word = 0;
    for (int j = 0; j < 8; ++j) {
      std::uint64_t eight;
      std::memcpy(&eight, bytes + 8 * j, 8);
      word |= ((eight * 0x0102040810204080ULL) >> 56) << (8 * j);
    }
    words[first / 64] = word;
  }
}

}  // namespace

[[gnu::target_clones("avx2", "default")]] void PairBlockFlags(const MarkerBlock& a, const MarkerBlock& b, std::size_t count,
                                                                bool sum_denominator, const FilterBounds& bounds,
                                                                std::uint64_t* distance_flags, std::uint64_t* coherence_flags) {
  constexpr double kDistanceMargin = 1e-6;
  constexpr float kCoherenceMargin = 1.5e-6f;
  // e_f >= e_low proves e >= distance_low, e_f <= e_high proves e <= distance_high; a NaN e_f
  // (a position missing) fails both tests and is not flagged.
  const float e_low = FloatAbove(bounds.distance_low * (1 + kDistanceMargin));
  const float e_high = FloatBelow(bounds.distance_high * (1 - kDistanceMargin));
  const float c_low = FloatAbove(bounds.coherence_low), c_high = FloatBelow(bounds.coherence_high);
  const float *__restrict ax = a.fx, *__restrict ay = a.fy, *__restrict az = a.fz, *__restrict bx = b.fx, *__restrict by = b.fy,
              *__restrict bz = b.fz;
  FlagWords(count, distance_flags, [&](std::size_t i) -> std::uint8_t {
    const float dx = ax[i] - bx[i], dy = ay[i] - by[i], dz = az[i] - bz[i];
    const float e = dx * dx + dy * dy + dz * dz;
    return (e < e_low) | (e > e_high);
  });
  if (coherence_flags == nullptr) return;
  const std::uint8_t *__restrict ag = a.gradient_ok, *__restrict bg = b.gradient_ok;
  const float *__restrict aux = a.fux, *__restrict auy = a.fuy, *__restrict auz = a.fuz, *__restrict an = a.fnorm,
              *__restrict bux = b.fux, *__restrict buy = b.fuy, *__restrict buz = b.fuz, *__restrict bn = b.fnorm;
  if (sum_denominator) {
    FlagWords(count, coherence_flags, [&](std::size_t i) -> std::uint8_t {
      const float cosine = aux[i] * bux[i] + auy[i] * buy[i] + auz[i] * buz[i];
      const float sum = an[i] + bn[i], product = an[i] * bn[i];
      const float c = 0.5f * sum - 0.5f * product * cosine;
      const float margin = kCoherenceMargin * (sum + product);
      const std::uint8_t ok = ag[i] & bg[i];
      return ok & !(c - margin >= c_low && c + margin <= c_high);
    });
  } else {
    FlagWords(count, coherence_flags, [&](std::size_t i) -> std::uint8_t {
      const float cosine = aux[i] * bux[i] + auy[i] * buy[i] + auz[i] * buz[i];
      const float sum = an[i] + bn[i];
      const float c = 0.5f * sum * (1.0f - cosine);
      const float margin = kCoherenceMargin * sum;
      const std::uint8_t ok = ag[i] & bg[i];
      return ok & !(c - margin >= c_low && c + margin <= c_high);
    });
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
  if (coherence == nullptr) return;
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
