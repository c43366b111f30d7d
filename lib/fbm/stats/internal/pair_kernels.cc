#include "fbm/stats/internal/pair_kernels.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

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

namespace {

// The filter's gradient at frame i of a block from the differences of its coordinates in double
// (each the exact difference of two floats).
inline void StoreFilterGradient(double dx, double dy, double dz, float* __restrict ux, float* __restrict uy, float* __restrict uz,
                                float* __restrict fnorm, std::uint8_t* __restrict ok, std::size_t i) {
  const double norm = std::sqrt(dx * dx + dy * dy + dz * dz);
  // In double: the unit gradient is within 2^-24 of exact once rounded to float.
  const double inverse = 1.0 / norm;
  ok[i] = norm > 0;  // false for NaN (a gap) and for a zero-length gradient
  ux[i] = static_cast<float>(dx * inverse);
  uy[i] = static_cast<float>(dy * inverse);
  uz[i] = static_cast<float>(dz * inverse);
  fnorm[i] = static_cast<float>(norm);
}

#if defined(__x86_64__)
// StoreFilterGradient for frames [from, to) of a block whose earlier frames are in it (fx[i -
// lag]), four at a time with the same double operations; returns the first frame not done.
__attribute__((target("avx2"))) std::size_t Avx2FilterGradients(const float* fx, const float* fy, const float* fz, std::size_t lag,
                                                                std::size_t from, std::size_t to, float* ux, float* uy, float* uz,
                                                                float* fnorm, std::uint8_t* ok) {
  const __m256d one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
  auto difference = [&](const float* c, std::size_t i) __attribute__((target("avx2"))) {
    return _mm256_sub_pd(_mm256_cvtps_pd(_mm_loadu_ps(c + i)), _mm256_cvtps_pd(_mm_loadu_ps(c + i - lag)));
  };
  std::size_t i = from;
  for (; i + 4 <= to; i += 4) {
    const __m256d dx = difference(fx, i), dy = difference(fy, i), dz = difference(fz, i);
    const __m256d norm = _mm256_sqrt_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz)));
    const __m256d inverse = _mm256_div_pd(one, norm);
    _mm_storeu_ps(ux + i, _mm256_cvtpd_ps(_mm256_mul_pd(dx, inverse)));
    _mm_storeu_ps(uy + i, _mm256_cvtpd_ps(_mm256_mul_pd(dy, inverse)));
    _mm_storeu_ps(uz + i, _mm256_cvtpd_ps(_mm256_mul_pd(dz, inverse)));
    _mm_storeu_ps(fnorm + i, _mm256_cvtpd_ps(norm));
    const auto usable = static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(norm, zero, _CMP_GT_OQ)));
    // Bit j of `usable` becomes byte j (0 or 1): spread by the multiplication, no carries.
    const std::uint32_t bytes = ((usable * 0x00204081u) & 0x01010101u);
    std::memcpy(ok + i, &bytes, 4);
  }
  return i;
}
#endif

}  // namespace

// The positions are copied first; a gradient whose earlier frame lies in the block takes both
// frames from those copies (the same floats as in xyz), four frames at a time in AVX2 where the
// CPU has it. It was one frame at a time, reading xyz again, and the fills were an eighth of
// `fbm infer --method paper` at 400 x 30 000.
[[gnu::target_clones("avx2", "default")]] void FillFilterBlock(const float* p, std::size_t first, std::size_t count, std::size_t lag,
                                                                 const MarkerBlock& out, bool gradients) {
  const float nan = NAN;
  float *__restrict fx = out.fx, *__restrict fy = out.fy, *__restrict fz = out.fz;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t f = first + i;
    fx[i] = p[3 * f];
    fy[i] = p[3 * f + 1];
    fz[i] = p[3 * f + 2];
  }
  if (!gradients) return;
  float *__restrict ux = out.fux, *__restrict uy = out.fuy, *__restrict uz = out.fuz, *__restrict fnorm = out.fnorm;
  std::uint8_t* __restrict ok = out.gradient_ok;
  std::size_t head = 0;  // the first `lag` frames of the capture have no gradient
  while (head < count && first + head < lag) ++head;
  for (std::size_t i = 0; i < head; ++i) {
    ux[i] = uy[i] = uz[i] = fnorm[i] = nan;
    ok[i] = 0;
  }
  // Frames whose earlier frame precedes the block.
  const std::size_t inside = std::min(count, std::max(head, lag));
  for (std::size_t i = head; i < inside; ++i) {
    const std::size_t f = first + i, b = 3 * (f - lag);
    StoreFilterGradient(double{p[3 * f]} - p[b], double{p[3 * f + 1]} - p[b + 1], double{p[3 * f + 2]} - p[b + 2], ux, uy, uz, fnorm,
                        ok, i);
  }
  std::size_t i = inside;
#if defined(__x86_64__)
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) i = Avx2FilterGradients(fx, fy, fz, lag, inside, count, ux, uy, uz, fnorm, ok);
#endif
  for (; i < count; ++i) {
    StoreFilterGradient(double{fx[i]} - fx[i - lag], double{fy[i]} - fy[i - lag], double{fz[i]} - fz[i - lag], ux, uy, uz, fnorm, ok,
                        i);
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

// std::nextafter(f, +inf) without the library call (it runs for every pair and block): one step
// of the bit pattern, away from zero for positive f and towards it for negative f.
static float NextUp(float f) {
  if (f != f || f == INFINITY) return f;
  if (f == 0) return std::numeric_limits<float>::denorm_min();
  const auto bits = std::bit_cast<std::uint32_t>(f);
  return std::bit_cast<float>(f > 0 ? bits + 1 : bits - 1);
}

float FloatAbove(double x) {
  const float f = static_cast<float>(x);
  return static_cast<double>(f) >= x ? f : NextUp(f);
}
float FloatBelow(double x) {
  const float f = static_cast<float>(x);
  return static_cast<double>(f) <= x ? f : -NextUp(-f);
}

namespace {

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

// The filter's tests, frame by frame: the scalar form of both paths below.
struct FlagTests {
  float e_low, e_high, c_low, c_high;  // FloatBounds'
  bool sum_denominator;
  std::uint8_t Distance(const MarkerBlock& a, const MarkerBlock& b, std::size_t i) const {
    const float dx = a.fx[i] - b.fx[i], dy = a.fy[i] - b.fy[i], dz = a.fz[i] - b.fz[i];
    const float e = dx * dx + dy * dy + dz * dz;
    return (e < e_low) | (e > e_high);
  }
  std::uint8_t Coherence(const MarkerBlock& a, const MarkerBlock& b, std::size_t i) const {
    const float cosine = a.fux[i] * b.fux[i] + a.fuy[i] * b.fuy[i] + a.fuz[i] * b.fuz[i];
    const float sum = a.fnorm[i] + b.fnorm[i];
    float c, margin;
    if (sum_denominator) {
      const float product = a.fnorm[i] * b.fnorm[i];
      c = 0.5f * sum - 0.5f * product * cosine;
      margin = kCoherenceMargin * (sum + product);
    } else {
      c = 0.5f * sum * (1.0f - cosine);
      margin = kCoherenceMargin * sum;
    }
    const std::uint8_t ok = a.gradient_ok[i] & b.gradient_ok[i];
    return ok & !(c - margin >= c_low && c + margin <= c_high);
  }
  static constexpr float kCoherenceMargin = 1.5e-6f;
};

[[gnu::target_clones("avx2", "default")]] void PortableFlags(const MarkerBlock& a, const MarkerBlock& b, std::size_t count,
                                                               const FlagTests& t, std::uint64_t* distance_flags,
                                                               std::uint64_t* coherence_flags) {
  const MarkerBlock &a_ = a, &b_ = b;
  FlagWords(count, distance_flags, [&](std::size_t i) { return t.Distance(a_, b_, i); });
  if (coherence_flags != nullptr) FlagWords(count, coherence_flags, [&](std::size_t i) { return t.Coherence(a_, b_, i); });
}

#if defined(__x86_64__)
// Flags of `count` frames as bits (FlagWords' layout): eight(f) gives the bits of frames
// f..f+7 from one AVX2 comparison's movemask, one(f) the flag of a single frame for the rest.
template <typename Eight, typename One>
__attribute__((target("avx2"))) inline void Avx2FlagWords(std::size_t count, std::uint64_t* words, Eight eight, One one) {
  for (std::size_t first = 0; first < count; first += 64) {
    const std::size_t n = std::min<std::size_t>(64, count - first);
    std::uint64_t word = 0;
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) word |= static_cast<std::uint64_t>(eight(first + i)) << i;
    for (; i < n; ++i) word |= static_cast<std::uint64_t>(one(first + i)) << i;
    words[first / 64] = word;
  }
}

// D^c's flags of Avx2Flags, the denominator chosen at compile time so that the loop has no
// branch (it then unrolls as the distance's does).
template <bool kSumDenominator>
__attribute__((target("avx2"))) void Avx2CoherenceFlags(const MarkerBlock& a, const MarkerBlock& b, std::size_t count,
                                                        const FlagTests& t, std::uint64_t* coherence_flags) {
  const __m256 c_low = _mm256_set1_ps(t.c_low), c_high = _mm256_set1_ps(t.c_high), half = _mm256_set1_ps(0.5f),
               one = _mm256_set1_ps(1.0f), k = _mm256_set1_ps(FlagTests::kCoherenceMargin);
  Avx2FlagWords(
      count, coherence_flags,
      [&](std::size_t f) __attribute__((target("avx2"))) {
        const __m256 cosine = _mm256_add_ps(
            _mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(a.fux + f), _mm256_loadu_ps(b.fux + f)),
                          _mm256_mul_ps(_mm256_loadu_ps(a.fuy + f), _mm256_loadu_ps(b.fuy + f))),
            _mm256_mul_ps(_mm256_loadu_ps(a.fuz + f), _mm256_loadu_ps(b.fuz + f)));
        const __m256 na = _mm256_loadu_ps(a.fnorm + f), nb = _mm256_loadu_ps(b.fnorm + f);
        const __m256 sum = _mm256_add_ps(na, nb);
        __m256 c, margin;
        if constexpr (kSumDenominator) {
          const __m256 product = _mm256_mul_ps(na, nb);
          c = _mm256_sub_ps(_mm256_mul_ps(half, sum), _mm256_mul_ps(_mm256_mul_ps(half, product), cosine));
          margin = _mm256_mul_ps(k, _mm256_add_ps(sum, product));
        } else {
          c = _mm256_mul_ps(_mm256_mul_ps(half, sum), _mm256_sub_ps(one, cosine));
          margin = _mm256_mul_ps(k, sum);
        }
        const __m256 inside = _mm256_and_ps(_mm256_cmp_ps(_mm256_sub_ps(c, margin), c_low, _CMP_GE_OQ),
                                            _mm256_cmp_ps(_mm256_add_ps(c, margin), c_high, _CMP_LE_OQ));
        // The eight usability bytes (0 or 1) of both, packed into bits as FlagWords does.
        std::uint64_t ga, gb;
        std::memcpy(&ga, a.gradient_ok + f, 8);
        std::memcpy(&gb, b.gradient_ok + f, 8);
        const auto usable = static_cast<unsigned>(((ga & gb) * 0x0102040810204080ULL) >> 56);
        return usable & ~static_cast<unsigned>(_mm256_movemask_ps(inside));
      },
      [&](std::size_t f) { return t.Coherence(a, b, f); });
}
// The same tests eight frames at a time in AVX2, with the same float operations in the same
// order (no FMA), each comparison's lanes turned into bits by a movemask: no bytes in between.
__attribute__((target("avx2"))) void Avx2Flags(const MarkerBlock& a, const MarkerBlock& b, std::size_t count, const FlagTests& t,
                                               std::uint64_t* distance_flags, std::uint64_t* coherence_flags) {
  const __m256 e_low = _mm256_set1_ps(t.e_low), e_high = _mm256_set1_ps(t.e_high);
  Avx2FlagWords(
      count, distance_flags,
      [&](std::size_t f) __attribute__((target("avx2"))) {
        const __m256 dx = _mm256_sub_ps(_mm256_loadu_ps(a.fx + f), _mm256_loadu_ps(b.fx + f));
        const __m256 dy = _mm256_sub_ps(_mm256_loadu_ps(a.fy + f), _mm256_loadu_ps(b.fy + f));
        const __m256 dz = _mm256_sub_ps(_mm256_loadu_ps(a.fz + f), _mm256_loadu_ps(b.fz + f));
        const __m256 e = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy)), _mm256_mul_ps(dz, dz));
        const __m256 beyond = _mm256_or_ps(_mm256_cmp_ps(e, e_low, _CMP_LT_OQ), _mm256_cmp_ps(e, e_high, _CMP_GT_OQ));
        return static_cast<unsigned>(_mm256_movemask_ps(beyond));
      },
      [&](std::size_t f) { return t.Distance(a, b, f); });
  if (coherence_flags == nullptr) return;
  if (t.sum_denominator) {
    Avx2CoherenceFlags<true>(a, b, count, t, coherence_flags);
  } else {
    Avx2CoherenceFlags<false>(a, b, count, t, coherence_flags);
  }
}
#endif

}  // namespace

FloatBounds ToFloatBounds(const FilterBounds& bounds) {
  constexpr double kDistanceMargin = 1e-6;
  // e_f >= e_low proves e >= distance_low, e_f <= e_high proves e <= distance_high; a NaN e_f
  // (a position missing) fails both tests and is not flagged.
  return {FloatAbove(bounds.distance_low * (1 + kDistanceMargin)), FloatBelow(bounds.distance_high * (1 - kDistanceMargin)),
          FloatAbove(bounds.coherence_low), FloatBelow(bounds.coherence_high)};
}

namespace {

FlagTests MakeFlagTests(const FloatBounds& f, bool sum_denominator) {
  return {f.distance_low, f.distance_high, f.coherence_low, f.coherence_high, sum_denominator};
}

}  // namespace

void PairBlockFlags(const MarkerBlock& a, const MarkerBlock& b, std::size_t count, bool sum_denominator, const FloatBounds& bounds,
                    std::uint64_t* distance_flags, std::uint64_t* coherence_flags) {
  const FlagTests t = MakeFlagTests(bounds, sum_denominator);
#if defined(__x86_64__)
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) return Avx2Flags(a, b, count, t, distance_flags, coherence_flags);
#endif
  PortableFlags(a, b, count, t, distance_flags, coherence_flags);
}

void PortablePairBlockFlags(const MarkerBlock& a, const MarkerBlock& b, std::size_t count, bool sum_denominator,
                            const FloatBounds& bounds, std::uint64_t* distance_flags, std::uint64_t* coherence_flags) {
  PortableFlags(a, b, count, MakeFlagTests(bounds, sum_denominator), distance_flags, coherence_flags);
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
