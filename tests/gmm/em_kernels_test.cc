// The EM step's fused pass (gmm/internal/em_kernels.h) against the Eigen expressions it replaced,
// which compute the same quantities a pass per operation and component: every double equal to
// the bit, for sizes around the block and quad boundaries, raw values and bins.
#include "fbm/gmm/internal/em_kernels.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "fbm/core/internal/vector_math.h"

namespace fbm::internal {
namespace {

constexpr bool kEigenPacketsAreSse2 = Eigen::internal::packet_traits<double>::Vectorizable &&
                                      Eigen::internal::packet_traits<double>::size == 2;

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

struct Case {
  Eigen::ArrayXd x, c, v;
  Eigen::ArrayXd weight, mean, sd;
};

Case MakeCase(std::size_t n, int k, bool binned, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Case t;
  const auto N = static_cast<Eigen::Index>(n);
  t.x.resize(N);
  t.c.setOnes(N);
  t.v.setZero(N);
  for (Eigen::Index i = 0; i < N; ++i) {
    t.x[i] = (i % 3 == 0 ? 5.0 : 0.0) + normal(rng) * (1.0 + i % 2);
    if (binned) t.c[i] = 1.0 + std::floor(unit(rng) * 40.0), t.v[i] = unit(rng) * 0.1;
  }
  t.weight.resize(k);
  t.mean.resize(k);
  t.sd.resize(k);
  for (int j = 0; j < k; ++j) {
    t.weight[j] = 0.2 + unit(rng);
    t.mean[j] = -2.0 + 9.0 * unit(rng);
    t.sd[j] = 0.3 + 2.0 * unit(rng);
  }
  t.weight /= t.weight.sum();
  return t;
}

TEST(EmKernels, FusedPassEqualsTheEigenExpressionsToTheBit) {
  if (!kEigenPacketsAreSse2) GTEST_SKIP() << "the fused sums follow Eigen's order for SSE2 packets; this build uses others";
  std::uint64_t seed = 1;
  for (const bool binned : {false, true}) {
    for (const std::size_t n : {1, 2, 3, 4, 5, 6, 7, 8, 9, 13, 255, 256, 257, 258, 259, 515, 1001, 5003}) {
      for (const int k : {1, 2, 3, 4, 5, 6, 9}) {
        const Case t = MakeCase(n, k, binned, ++seed);
        const auto N = static_cast<Eigen::Index>(n);
        // The expressions of the EM step before the fused pass.
        Eigen::ArrayXXd r(N, k);
        for (int j = 0; j < k; ++j) {
          const double offset = std::log(t.weight[j]) - std::log(t.sd[j]) - 0.5 * std::log(2.0 * std::numbers::pi);
          r.col(j) = offset - ((t.x - t.mean[j]).square() + t.v) * (0.5 / (t.sd[j] * t.sd[j]));
        }
        Eigen::ArrayXd top = r.col(0);
        for (int j = 1; j < k; ++j) top = top.max(r.col(j));
        Eigen::ArrayXd total = Eigen::ArrayXd::Zero(N);
        for (int j = 0; j < k; ++j) {
          ExpDifferenceArray(r.col(j).data(), top.data(), r.col(j).data(), n);
          total += r.col(j);
        }
        // The fused pass.
        Eigen::ArrayXd offset(k), scale(k);
        for (int j = 0; j < k; ++j) {
          offset[j] = std::log(t.weight[j]) - std::log(t.sd[j]) - 0.5 * std::log(2.0 * std::numbers::pi);
          scale[j] = 0.5 / (t.sd[j] * t.sd[j]);
        }
        EmPassInput in;
        in.n = n;
        in.x = t.x.data();
        in.count = t.c.data();
        in.within = t.v.data();
        in.k = k;
        in.offset = offset.data();
        in.mean = t.mean.data();
        in.scale = scale.data();
        Eigen::ArrayXd f_top(N), f_total(N), weight_sum(k), moment_sum(k);
        Eigen::ArrayXXd resp(N, k);
        std::vector<double> scratch(EmPassScratchSize(k));
        double log_likelihood = 0;
        EmPassOutput out{f_top.data(), f_total.data(), resp.data(), weight_sum.data(), moment_sum.data(), &log_likelihood};
        EmResponsibilityPass(in, out, scratch.data());
        EXPECT_EQ(Bits(log_likelihood), Bits((t.c * (top + total.log())).sum())) << "n " << n << " k " << k;
        for (Eigen::Index i = 0; i < N; ++i) {
          ASSERT_EQ(Bits(f_top[i]), Bits(top[i])) << "n " << n << " k " << k << " i " << i;
          ASSERT_EQ(Bits(f_total[i]), Bits(total[i])) << "n " << n << " k " << k << " i " << i;
        }
        Eigen::ArrayXd means(k), squares(k);
        for (int j = 0; j < k; ++j) means[j] = moment_sum[j] / weight_sum[j];
        WeightedSquareSums(n, k, resp.data(), t.x.data(), t.v.data(), means.data(), squares.data());
        for (int j = 0; j < k; ++j) {
          const Eigen::ArrayXd w = r.col(j) / total * t.c;
          for (Eigen::Index i = 0; i < N; ++i) ASSERT_EQ(Bits(resp(i, j)), Bits(w[i])) << "n " << n << " k " << k;
          const double nk = w.sum();
          EXPECT_EQ(Bits(weight_sum[j]), Bits(nk)) << "n " << n << " k " << k << " j " << j;
          EXPECT_EQ(Bits(moment_sum[j]), Bits((w * t.x).sum())) << "n " << n << " k " << k << " j " << j;
          const double mean = (w * t.x).sum() / nk;
          EXPECT_EQ(Bits(squares[j]), Bits((w * ((t.x - mean).square() + t.v)).sum())) << "n " << n << " k " << k << " j " << j;
        }
      }
    }
  }
}

// The pass's log is Eigen's packet log: the same double as Eigen's .log() of whole packets, over
// the whole double range (the pass sees totals in [1, k]), subnormals and special values.
TEST(EmKernels, LogIsEigensPacketLog) {
  if (!kEigenPacketsAreSse2) GTEST_SKIP() << "the pass's log is Eigen's for SSE2 packets; this build uses others";
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> values = {1.0,     2.0, 0.5, 6.0, std::sqrt(0.5), std::nextafter(std::sqrt(0.5), 0.0), 1e-310, 5e-324,
                                0.0,     -0.0, -1.0, INFINITY, -INFINITY, std::numeric_limits<double>::quiet_NaN(),
                                1.7e308, 2.2250738585072014e-308};
  for (int i = 0; i < 200000; ++i) values.push_back(1.0 + 5.0 * unit(rng));  // the pass's totals
  for (int i = 0; i < 200000; ++i) values.push_back(std::exp((unit(rng) - 0.5) * 1400.0));
  if (values.size() % 2) values.push_back(3.0);  // whole packets: Eigen's scalar tail uses std::log
  const Eigen::Map<const Eigen::ArrayXd> in(values.data(), static_cast<Eigen::Index>(values.size()));
  const Eigen::ArrayXd expected = in.log();
  std::vector<double> got(values.size());
  EigenPacketLogArray(values.data(), got.data(), values.size());
  int mismatches = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double e = expected[static_cast<Eigen::Index>(i)];
    const bool same = std::isnan(e) ? std::isnan(got[i]) : Bits(got[i]) == Bits(e);
    if (!same && ++mismatches <= 5) ADD_FAILURE() << "log(" << values[i] << "): " << got[i] << " against Eigen's " << e;
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(EmKernels, LaneSumOrderIsEigensAndDiffersFromSequential) {
  if (!kEigenPacketsAreSse2) GTEST_SKIP() << "the lane order is Eigen's for SSE2 packets; this build uses others";
  // Terms whose sum depends on the order: the lane order must give Eigen's .sum(), which here
  // differs from a sequential sum (so the test can tell them apart).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int differs_from_sequential = 0;
  for (std::size_t n = 1; n <= 41; ++n) {
    Eigen::ArrayXd t(static_cast<Eigen::Index>(n));
    for (auto& v : t) v = u(rng) * std::pow(10.0, static_cast<int>(u(rng) * 12));
    double lanes[4] = {-0.0, -0.0, -0.0, -0.0};
    const std::size_t quads = n & ~std::size_t{3};
    for (std::size_t i = 0; i < quads; ++i) lanes[i % 4] += t[static_cast<Eigen::Index>(i)];
    const double lane_sum = FinishLaneSum(lanes, t.data() + quads, n - quads);
    EXPECT_EQ(Bits(lane_sum), Bits(t.sum())) << "n " << n;
    double sequential = 0;
    for (double v : t) sequential += v;
    differs_from_sequential += sequential != lane_sum;
  }
  EXPECT_GT(differs_from_sequential, 5);
}

}  // namespace
}  // namespace fbm::internal
