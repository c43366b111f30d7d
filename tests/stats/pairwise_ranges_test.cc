#include "fbm/stats/pairwise_ranges.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "fbm/stats/internal/pair_kernels.h"
#include "fbm/stats/quantile.h"
#include "fbm/synth/rigid_chain.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

double SortedPercentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1) * p / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - std::floor(h)) * (v[hi] - v[lo]);
}

// Eqs. (1)-(3) written out directly, one pair at a time, with Eigen vectors and a full sort.
void BruteForce(const Trajectories& t, int a, int b, bool sum_denominator, double* re, double* rc) {
  std::vector<double> de, dc;
  for (int f = 0; f < t.NumFrames(); ++f) {
    if (!t.IsValid(a, f) || !t.IsValid(b, f)) continue;
    de.push_back((t.Position(a, f) - t.Position(b, f)).norm());
    if (f == 0 || !t.IsValid(a, f - 1) || !t.IsValid(b, f - 1)) continue;
    const Eigen::Vector3d ga = t.Position(a, f) - t.Position(a, f - 1), gb = t.Position(b, f) - t.Position(b, f - 1);
    if (ga.norm() == 0 || gb.norm() == 0) continue;
    const double cosine = ga.dot(gb) / (sum_denominator ? ga.norm() + gb.norm() : ga.norm() * gb.norm());
    dc.push_back(0.5 * (ga.norm() + gb.norm()) * (1 - cosine));
  }
  *re = SortedPercentile(de, 99.5) - SortedPercentile(de, 0.5);
  *rc = SortedPercentile(dc, 99) - SortedPercentile(dc, 1);
}

// The filter's float bounds against std::nextafter: the float nearest above (below) a double,
// across magnitudes, signs, zeros, denormals, infinities and values beyond float range.
TEST(PairKernels, FloatBoundsAreTheNearestFloats) {
  auto above = [](double x) {
    const float f = static_cast<float>(x);
    return static_cast<double>(f) >= x ? f : std::nextafter(f, INFINITY);
  };
  auto below = [](double x) {
    const float f = static_cast<float>(x);
    return static_cast<double>(f) <= x ? f : std::nextafter(f, -INFINITY);
  };
  std::vector<double> xs = {0.0, -0.0, 1e-46, -1e-46, 1e-40, -1e-40, 1e39, -1e39, 3.4028234e38, -3.4028234e38, INFINITY, -INFINITY,
                            1.0, -1.0, 0.1, -0.1};
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> mantissa(-1, 1);
  std::uniform_int_distribution<int> exponent(-160, 140);
  for (int i = 0; i < 20000; ++i) xs.push_back(std::ldexp(mantissa(rng), exponent(rng)));
  for (const double x : xs) {
    EXPECT_EQ(std::bit_cast<std::uint32_t>(internal::FloatAbove(x)), std::bit_cast<std::uint32_t>(above(x))) << x;
    EXPECT_EQ(std::bit_cast<std::uint32_t>(internal::FloatBelow(x)), std::bit_cast<std::uint32_t>(below(x))) << x;
  }
}

// The float filter's flags (bits, eight or 64 frames at a time on AVX2) against the tests
// written in double, frame by frame, for block lengths that are not multiples of 8 or 64, with
// missing positions (never flagged) and unusable gradients (never flagged for D^c), both
// denominators, on both paths (AVX2 where the CPU has it, and the portable one). Frames within
// 1e-3 (relative) of a threshold may go either way and are skipped.
TEST(PairKernels, FlagBitsAreTheThresholdTests) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (std::size_t count : {1u, 7u, 8u, 9u, 63u, 64u, 65u, 200u, 256u}) {
    std::vector<float> f(2 * 7 * count);
    std::vector<std::uint8_t> ok(2 * count);
    internal::MarkerBlock m[2];
    for (int k = 0; k < 2; ++k) {
      float* p = &f[k * 7 * count];
      m[k].fx = p, m[k].fy = p + count, m[k].fz = p + 2 * count, m[k].fux = p + 3 * count, m[k].fuy = p + 4 * count,
      m[k].fuz = p + 5 * count, m[k].fnorm = p + 6 * count, m[k].gradient_ok = &ok[k * count];
      for (std::size_t i = 0; i < count; ++i) {
        m[k].fx[i] = 10 * u(rng), m[k].fy[i] = 10 * u(rng), m[k].fz[i] = 10 * u(rng);
        if (rng() % 9 == 0) m[k].fx[i] = NAN;
        Eigen::Vector3f g(u(rng), u(rng), u(rng));
        g.normalize();
        m[k].fux[i] = g.x(), m[k].fuy[i] = g.y(), m[k].fuz[i] = g.z(), m[k].fnorm[i] = 2 + 2 * u(rng);
        m[k].gradient_ok[i] = rng() % 7 != 0;
      }
    }
    for (auto [sum_denominator, portable] : {std::pair{false, false}, std::pair{true, false}, std::pair{false, true}, std::pair{true, true}}) {
      const internal::FilterBounds bounds{40.0, 150.0, 0.8, 2.5};
      std::vector<std::uint64_t> distance((count + 63) / 64, ~0ULL), coherence(distance.size(), ~0ULL);
      (portable ? internal::PortablePairBlockFlags : internal::PairBlockFlags)(m[0], m[1], count, sum_denominator,
                                                                              internal::ToFloatBounds(bounds), distance.data(),
                                                                              coherence.data());
      int flagged = 0, skipped = 0;
      for (std::size_t i = 0; i < count; ++i) {
        const bool d_bit = (distance[i / 64] >> (i % 64)) & 1, c_bit = (coherence[i / 64] >> (i % 64)) & 1;
        const double dx = double{m[0].fx[i]} - m[1].fx[i], dy = double{m[0].fy[i]} - m[1].fy[i], dz = double{m[0].fz[i]} - m[1].fz[i];
        const double e = dx * dx + dy * dy + dz * dz;
        if (std::isnan(e)) {
          EXPECT_FALSE(d_bit) << "frame " << i << " of " << count;
        } else if (std::abs(e - bounds.distance_low) < 1e-3 * e || std::abs(e - bounds.distance_high) < 1e-3 * e) {
          ++skipped;
        } else {
          EXPECT_EQ(d_bit, e < bounds.distance_low || e > bounds.distance_high) << "frame " << i << " of " << count;
          flagged += d_bit;
        }
        const double cosine = double{m[0].fux[i]} * m[1].fux[i] + double{m[0].fuy[i]} * m[1].fuy[i] + double{m[0].fuz[i]} * m[1].fuz[i];
        const double na = m[0].fnorm[i], nb = m[1].fnorm[i];
        const double c = sum_denominator ? 0.5 * (na + nb) - 0.5 * na * nb * cosine : 0.5 * (na + nb) * (1 - cosine);
        if (!(m[0].gradient_ok[i] && m[1].gradient_ok[i])) {
          EXPECT_FALSE(c_bit) << "frame " << i << " of " << count;
        } else if (std::abs(c - bounds.coherence_low) > 1e-3 && std::abs(c - bounds.coherence_high) > 1e-3) {
          EXPECT_EQ(c_bit, c < bounds.coherence_low || c > bounds.coherence_high) << "frame " << i << " of " << count;
        }
      }
      for (std::size_t i = count; i < 64 * distance.size(); ++i) {
        EXPECT_FALSE((distance[i / 64] >> (i % 64)) & 1) << "bit past the block";
        EXPECT_FALSE((coherence[i / 64] >> (i % 64)) & 1) << "bit past the block";
      }
      if (count >= 64) {
        EXPECT_GT(flagged, 0);
      }
    }
  }
}

TEST(PairwiseRanges, AgreesWithBruteForceWithGaps) {
  const Capture cap = testing::MakeRandomCapture({.num_markers = 7, .num_frames = 400, .gap_fraction = 0.15, .seed = 12});
  for (auto cosine : {CosineDenominator::kProductOfNorms, CosineDenominator::kSumOfNorms}) {
    PairwiseRangeOptions o;
    o.cosine = cosine;
    const PairwiseRanges r = ComputePairwiseRanges(o, cap.points);
    for (int a = 0; a < 7; ++a) {
      EXPECT_EQ(r.distance_range(a, a), 0.0);
      for (int b = a + 1; b < 7; ++b) {
        double re, rc;
        BruteForce(cap.points, a, b, cosine == CosineDenominator::kSumOfNorms, &re, &rc);
        EXPECT_NEAR(r.distance_range(a, b), re, 1e-9 * (1 + re));
        EXPECT_NEAR(r.coherence_range(a, b), rc, 1e-9 * (1 + rc));
        EXPECT_EQ(r.distance_range(b, a), r.distance_range(a, b));
      }
    }
  }
}

// The formulas of eqs. (1)-(3) one pair at a time in the scalar order of operations (double
// from the float positions), with a selection-based percentile: the tiled, blocked and
// vectorised computation must give the same doubles, bit for bit, across tile edges (70
// markers: three tiles of 32), block edges (1 300 frames: blocks of 256) and gaps, for every
// percentile method, both cosines and a gradient lag.
void ScalarReference(const Trajectories& t, int a, int b, const PairwiseRangeOptions& o, double* re, double* rc, int* ne,
                     int* nc) {
  std::vector<double> de, dc;
  const float *pa = t.MarkerData(a), *pb = t.MarkerData(b);
  const int lag = o.gradient_lag_frames;
  auto gradient = [&](const float* p, int f, double g[3]) {
    if (f < lag || !std::isfinite(p[3 * f]) || !std::isfinite(p[3 * (f - lag)])) return 0.0;
    for (int c = 0; c < 3; ++c) g[c] = double{p[3 * f + c]} - p[3 * (f - lag) + c];
    return std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  };
  for (int f = 0; f < t.NumFrames(); ++f) {
    if (!t.IsValid(a, f) || !t.IsValid(b, f)) continue;
    const double dx = double{pa[3 * f]} - pb[3 * f], dy = double{pa[3 * f + 1]} - pb[3 * f + 1], dz = double{pa[3 * f + 2]} - pb[3 * f + 2];
    de.push_back(std::sqrt(dx * dx + dy * dy + dz * dz));
    double ga[3], gb[3];
    const double na = gradient(pa, f, ga), nb = gradient(pb, f, gb);
    if (na > 0 && nb > 0) {
      const double dot = ga[0] * gb[0] + ga[1] * gb[1] + ga[2] * gb[2];
      const double cosine = o.cosine == CosineDenominator::kSumOfNorms ? dot / (na + nb) : dot / (na * nb);
      dc.push_back(0.5 * (na + nb) * (1.0 - cosine));
    }
  }
  *ne = static_cast<int>(de.size());
  *nc = static_cast<int>(dc.size());
  *re = InterPercentileRange(de, o.distance_low_percent, o.distance_high_percent, o.quantile);
  *rc = InterPercentileRange(dc, o.coherence_low_percent, o.coherence_high_percent, o.quantile);
}

// Every pair of `t` against ScalarReference: counts, R^E and (when computed) R^c bit for bit;
// without R^c its cells are NaN.
void ExpectBitIdentical(const Trajectories& t, const PairwiseRangeOptions& o) {
  const PairwiseRanges r = ComputePairwiseRanges(o, t);
  for (int a = 0; a < t.NumMarkers(); ++a) {
    for (int b = a + 1; b < t.NumMarkers(); ++b) {
      double re, rc;
      int ne, nc;
      ScalarReference(t, a, b, o, &re, &rc, &ne, &nc);
      ASSERT_EQ(r.common_frames(a, b), ne) << a << " " << b;
      ASSERT_EQ(r.gradient_frames(a, b), nc) << a << " " << b;
      ASSERT_EQ(r.distance_range(a, b), re) << a << " " << b;
      ASSERT_EQ(r.distance_range(b, a), re) << a << " " << b;
      if (o.coherence) {
        ASSERT_EQ(r.coherence_range(a, b), rc) << a << " " << b;
      } else {
        ASSERT_TRUE(std::isnan(r.coherence_range(a, b))) << a << " " << b;
      }
    }
  }
}

// The filter block of one marker against its formulas frame by frame, read from the positions
// directly: the same floats (bit for bit; NaN where undefined) for blocks at the capture's start
// and inside it, lengths that are not multiples of the four frames the AVX2 path takes, lags
// longer than a block, gaps and repeated positions (zero-length gradients, unusable).
TEST(PairKernels, FilterBlockIsEachFramesGradient) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const std::size_t n = 700;
  std::vector<float> xyz(3 * n);
  for (std::size_t f = 0; f < n; ++f) {
    for (int k = 0; k < 3; ++k) xyz[3 * f + k] = 800 * u(rng) + (f > 0 ? xyz[3 * (f - 1) + k] : 0.0f);
    if (f > 0 && rng() % 11 == 0) std::copy_n(&xyz[3 * (f - 1)], 3, &xyz[3 * f]);  // no motion
  }
  for (std::size_t f = 0; f < n; ++f) {
    if (rng() % 13 == 0) xyz[3 * f + rng() % 3] = NAN;
  }
  auto same = [](float x, float y) { return std::bit_cast<std::uint32_t>(x) == std::bit_cast<std::uint32_t>(y) || (x != x && y != y); };
  for (std::size_t lag : {1u, 2u, 3u, 5u, 300u}) {
    for (auto [first, count] : {std::pair<std::size_t, std::size_t>{0, 256}, {0, 3}, {1, 13}, {256, 256}, {261, 255}, {640, 60}}) {
      std::vector<float> f(7 * count);
      std::vector<std::uint8_t> ok(count, 7);
      const internal::MarkerBlock m{.x = nullptr, .y = nullptr, .z = nullptr, .gx = nullptr, .gy = nullptr, .gz = nullptr, .norm = nullptr,
                                    .fx = f.data(), .fy = f.data() + count, .fz = f.data() + 2 * count, .fux = f.data() + 3 * count,
                                    .fuy = f.data() + 4 * count, .fuz = f.data() + 5 * count, .fnorm = f.data() + 6 * count,
                                    .gradient_ok = ok.data()};
      internal::FillFilterBlock(xyz.data(), first, count, lag, m, true);
      int usable = 0;
      for (std::size_t i = 0; i < count; ++i) {
        const std::size_t g = first + i;
        SCOPED_TRACE("lag " + std::to_string(lag) + " frame " + std::to_string(g));
        EXPECT_TRUE(same(m.fx[i], xyz[3 * g]) && same(m.fy[i], xyz[3 * g + 1]) && same(m.fz[i], xyz[3 * g + 2]));
        if (g < lag) {
          EXPECT_EQ(ok[i], 0);
          EXPECT_TRUE(std::isnan(m.fux[i]) && std::isnan(m.fnorm[i]));
          continue;
        }
        const double d[3] = {double{xyz[3 * g]} - xyz[3 * (g - lag)], double{xyz[3 * g + 1]} - xyz[3 * (g - lag) + 1],
                             double{xyz[3 * g + 2]} - xyz[3 * (g - lag) + 2]};
        const double norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        EXPECT_EQ(ok[i], norm > 0 ? 1 : 0);
        usable += norm > 0;
        EXPECT_TRUE(same(m.fnorm[i], static_cast<float>(norm)));
        const double inverse = 1.0 / norm;
        EXPECT_TRUE(same(m.fux[i], static_cast<float>(d[0] * inverse)) && same(m.fuy[i], static_cast<float>(d[1] * inverse)) &&
                    same(m.fuz[i], static_cast<float>(d[2] * inverse)));
      }
      if (first + count > lag + 8) {
        EXPECT_GT(usable, 0);
      }
    }
  }
}

TEST(PairwiseRanges, BitIdenticalToTheScalarFormulasAcrossTilesAndBlocks) {
  const Capture cap = testing::MakeRandomCapture({.num_markers = 70, .num_frames = 1300, .gap_fraction = 0.1, .seed = 31});
  struct Variant {
    QuantileMethod method;
    CosineDenominator cosine;
    int lag;
    double low, high;
  };
  for (const Variant& v : {Variant{QuantileMethod::kLinear, CosineDenominator::kProductOfNorms, 1, 0.5, 99.5},
                           Variant{QuantileMethod::kNearest, CosineDenominator::kSumOfNorms, 3, 0.5, 99.5},
                           Variant{QuantileMethod::kMidpoint, CosineDenominator::kProductOfNorms, 2, 10, 90},
                           Variant{QuantileMethod::kLower, CosineDenominator::kProductOfNorms, 1, 0, 100},
                           Variant{QuantileMethod::kHigher, CosineDenominator::kProductOfNorms, 1, 25, 75}}) {
    PairwiseRangeOptions o;
    o.quantile = v.method;
    o.cosine = v.cosine;
    o.gradient_lag_frames = v.lag;
    o.distance_low_percent = v.low;
    o.distance_high_percent = v.high;
    o.num_threads = 2;
    SCOPED_TRACE(std::string(QuantileMethodName(v.method)) + " lag " + std::to_string(v.lag));
    ExpectBitIdentical(cap.points, o);
  }
}

// Series from 256 frames seed their tails from a sample of frames (every 16th here): still
// bit-identical,
// with gaps, and when the sample misleads. In the second capture every sampled frame is a peak
// of a 16-frame oscillation, so the sample's thresholds are too tight, the tails say so and
// those pairs run again unseeded.
TEST(PairwiseRanges, SampledThresholdsKeepLongSeriesExact) {
  const Capture cap = testing::MakeRandomCapture({.num_markers = 18, .num_frames = 9000, .gap_fraction = 0.05, .seed = 32});
  PairwiseRangeOptions o;
  o.num_threads = 2;
  ExpectBitIdentical(cap.points, o);
  // Below 256 frames the tails start unseeded.
  ExpectBitIdentical(testing::MakeRandomCapture({.num_markers = 20, .num_frames = 200, .gap_fraction = 0.1, .seed = 33}).points, o);
  Trajectories t(3, 8192);  // 8 192 frames: the sample takes every 16th
  std::mt19937_64 rng(4);
  std::normal_distribution<double> z;
  for (int f = 0; f < 8192; ++f) {
    const double wave = 40.0 * std::cos(2 * M_PI * f / 16.0);  // +40 on every sampled frame
    t.SetPosition(0, f, {z(rng), z(rng), z(rng)});
    t.SetPosition(1, f, {300.0 + wave + z(rng), 0.5 * f / 8192.0 * wave, z(rng)});
    t.SetPosition(2, f, {-200.0 - wave + z(rng), 100.0 + z(rng), 3.0 * z(rng)});
  }
  ExpectBitIdentical(t, o);
}

// R^E alone (`coherence = false`, what `--method auto` computes): the same R^E and frame counts
// to the bit as the scalar formulas, across tiles, blocks, gaps and seeded long series, no R^c,
// and the same pairs known.
TEST(PairwiseRanges, DistanceOnlyGivesTheSameDistanceRangesAndNoCoherence) {
  PairwiseRangeOptions o;
  o.num_threads = 2;
  o.coherence = false;
  for (const Capture& cap : {testing::MakeRandomCapture({.num_markers = 70, .num_frames = 1300, .gap_fraction = 0.1, .seed = 31}),
                             testing::MakeRandomCapture({.num_markers = 18, .num_frames = 9000, .gap_fraction = 0.05, .seed = 32}),
                             testing::MakeRandomCapture({.num_markers = 20, .num_frames = 200, .gap_fraction = 0.1, .seed = 33})}) {
    ExpectBitIdentical(cap.points, o);
    EXPECT_EQ(ComputePairwiseRanges(o, cap.points).coherence_range(0, 0), 0.0);
  }
  // A marker seen in every other frame, and one that never moves, have no gradient: their pairs
  // are unknown with R^c and without it.
  Trajectories t(3, 200);
  for (int f = 0; f < 200; ++f) {
    if (f % 2 == 0) t.SetPosition(0, f, Eigen::Vector3d(f, 1, 2));
    t.SetPosition(1, f, Eigen::Vector3d(f + 50.0 + std::sin(f), 0, 0));
    t.SetPosition(2, f, Eigen::Vector3d(1500, 1500, 7));
  }
  PairwiseRangeOptions with = o;
  with.coherence = true;
  for (const PairwiseRanges& r : {ComputePairwiseRanges(with, t), ComputePairwiseRanges(o, t)}) {
    EXPECT_FALSE(r.Known(0, 1));
    EXPECT_FALSE(r.Known(1, 2));
    EXPECT_EQ(r.common_frames(0, 1), 100);
    EXPECT_EQ(r.common_frames(1, 2), 200);
    EXPECT_EQ(r.gradient_frames(0, 1), 0);
    EXPECT_EQ(r.unknown_pairs.size(), 3u);
  }
}

TEST(PairwiseRanges, ThreadCountDoesNotChangeTheResult) {
  const Capture cap = testing::MakeRandomCapture({.num_markers = 40, .num_frames = 700, .gap_fraction = 0.05, .seed = 13});
  PairwiseRangeOptions one, two;
  one.num_threads = 1;
  two.num_threads = 2;
  const PairwiseRanges a = ComputePairwiseRanges(one, cap.points), b = ComputePairwiseRanges(two, cap.points);
  EXPECT_EQ(a.distance_range, b.distance_range);
  EXPECT_EQ(a.coherence_range, b.coherence_range);
}

// The progress callback counts every pair once, from whichever thread finished it, and does not
// change the result.
TEST(PairwiseRanges, ProgressCountsEveryPairOnce) {
  const Capture cap = testing::MakeRandomCapture({.num_markers = 70, .num_frames = 300, .gap_fraction = 0.05, .seed = 14});
  PairwiseRangeOptions quiet, counted;
  std::atomic<std::size_t> pairs{0}, calls{0};
  counted.num_threads = 2;
  counted.on_pairs_done = [&](std::size_t n) {
    pairs += n;
    ++calls;
  };
  const PairwiseRanges a = ComputePairwiseRanges(quiet, cap.points), b = ComputePairwiseRanges(counted, cap.points);
  EXPECT_EQ(pairs.load(), 70u * 69u / 2u);
  EXPECT_EQ(calls.load(), 6u);  // tiles of 32: 3 tiles, 6 tile pairs
  EXPECT_EQ(a.distance_range, b.distance_range);
  EXPECT_EQ(a.coherence_range, b.coherence_range);
}

TEST(PairwiseRanges, RigidPairWithNoiseIsTheNoiseFloor) {
  // Two markers of one segment with isotropic noise sigma each: D = |d + e|, e ~ N(0, 2 sigma^2 I);
  // for |d| >> sigma, D ~ |d| + N(0, 2 sigma^2), so R^E = (z_0.995 - z_0.005) sqrt(2) sigma.
  constexpr double kSigma = 0.5;
  const double expected = 2 * 2.5758293035489 * std::sqrt(2.0) * kSigma;
  synth::RigidChainTruth truth;
  const Capture c = synth::GenerateRigidChain({.num_segments = 1, .markers_per_segment = 2, .noise_mm = kSigma,
                                               .seconds = 200, .seed = 3}, &truth);
  const PairwiseRanges r = ComputePairwiseRanges({}, c.points);
  EXPECT_NEAR(r.distance_range(0, 1), expected, 0.05 * expected);  // 20 000 frames: a few % sampling error
}

TEST(PairwiseRanges, RigidPairWithoutNoiseHasNoRange) {
  const Capture c = synth::GenerateRigidChain({.num_segments = 2, .markers_per_segment = 2, .seconds = 10});
  const PairwiseRanges r = ComputePairwiseRanges({}, c.points);
  EXPECT_LT(r.distance_range(0, 1), 2e-3);  // float storage only
  EXPECT_GT(r.distance_range(0, 2), 10.0);  // across the joint
}

TEST(PairwiseRanges, IdenticalMotionHasZeroCoherence) {
  // Pure translation: every gradient of A equals B's, so cos = 1 and D^c = 0 in every frame.
  Trajectories t(2, 100);
  for (int f = 0; f < 100; ++f) {
    const Eigen::Vector3d p(std::sin(0.1 * f) * 100, f * 3.0, std::cos(0.05 * f) * 50);
    t.SetPosition(0, f, p);
    t.SetPosition(1, f, p + Eigen::Vector3d(64, 32, 16));
  }
  const PairwiseRanges r = ComputePairwiseRanges({}, t);
  EXPECT_LT(r.coherence_range(0, 1), 1e-3);
  EXPECT_LT(r.distance_range(0, 1), 1e-3);
}

TEST(PairwiseRanges, TooFewCommonFramesIsUnknownNotZero) {
  Trajectories t(3, 100);
  for (int f = 0; f < 100; ++f) {
    const Eigen::Vector3d p(f, 2.0 * f, 0.5 * f * f);
    if (f < 50) t.SetPosition(0, f, p);
    if (f >= 50) t.SetPosition(1, f, p);
    t.SetPosition(2, f, p * 1.5);
  }
  const PairwiseRanges r = ComputePairwiseRanges({}, t);
  EXPECT_TRUE(std::isnan(r.distance_range(0, 1)));
  EXPECT_TRUE(std::isnan(r.coherence_range(0, 1)));
  EXPECT_FALSE(r.Known(0, 1));
  EXPECT_TRUE(r.Known(0, 2));
  ASSERT_EQ(r.unknown_pairs.size(), 1u);
  EXPECT_EQ(r.unknown_pairs[0], (std::pair<int, int>{0, 1}));
  EXPECT_EQ(r.common_frames(0, 1), 0);
  EXPECT_EQ(r.common_frames(0, 2), 50);
}

TEST(PairwiseRanges, ZeroLengthGradientsAreExcluded) {
  // Marker 0 rests for the first half: only the moving half contributes to R^c.
  Trajectories t(2, 200);
  for (int f = 0; f < 200; ++f) {
    const Eigen::Vector3d p(f < 100 ? 0.0 : f - 100.0, 1, 2);
    t.SetPosition(0, f, p);
    t.SetPosition(1, f, Eigen::Vector3d(10.0 * f, 0, 0));
  }
  const PairwiseRanges r = ComputePairwiseRanges({}, t);
  EXPECT_EQ(r.gradient_frames(0, 1), 99);
  EXPECT_EQ(r.common_frames(0, 1), 200);
}

TEST(PairwiseRanges, InvalidOptionsAreRefused) {
  PairwiseRangeOptions o;
  o.distance_low_percent = 60;
  o.distance_high_percent = 40;
  EXPECT_THROW(ComputePairwiseRanges(o, Trajectories(2, 2)), Error);
}

}  // namespace
}  // namespace fbm
