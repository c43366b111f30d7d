#include "fbm/gmm/threshold.h"

#include <cmath>

#include <gtest/gtest.h>

namespace fbm {
namespace {

// Bisection on the difference of weighted densities: the numeric reference for o(g1, g2).
double NumericCrossing(const GaussianComponent& a, const GaussianComponent& b) {
  GaussianMixture g{{a, b}};
  auto f = [&](double x) { return g.WeightedDensity(0, x) - g.WeightedDensity(1, x); };
  double lo = a.mean, hi = b.mean;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(Threshold, CrossingMatchesNumericRoot) {
  const std::vector<std::pair<GaussianComponent, GaussianComponent>> cases = {
      {{0.5, 0, 1}, {0.5, 10, 1}},   {{0.2, 2, 0.5}, {0.8, 20, 4}}, {{0.7, 5, 2}, {0.3, 9, 0.7}},
      {{0.5, 1, 3}, {0.5, 12, 1}},   {{0.9, 3, 1}, {0.1, 30, 10}},
  };
  for (const auto& [a, b] : cases) {
    bool found = false;
    const double o = WeightedDensityCrossing(a, b, &found);
    ASSERT_TRUE(found) << a.mean << " " << b.mean;
    EXPECT_NEAR(o, NumericCrossing(a, b), 1e-9 * (1 + std::abs(o)));
  }
}

TEST(Threshold, EqualComponentsCrossHalfway) {
  bool found = false;
  EXPECT_NEAR(WeightedDensityCrossing({0.5, 2, 1.5}, {0.5, 8, 1.5}, &found), 5.0, 1e-12);
  EXPECT_TRUE(found);
}

TEST(Threshold, NoCrossingBetweenTheMeans) {
  bool found = true;
  // g1 so heavy and wide that it dominates all of [mu1, mu2].
  EXPECT_EQ(WeightedDensityCrossing({0.99, 0, 10}, {0.01, 1, 1}, &found), 1.0);
  EXPECT_FALSE(found);
  // g2 dominates everywhere in between, even at mu1.
  EXPECT_EQ(WeightedDensityCrossing({0.01, 0, 1}, {0.99, 1, 10}, &found), 0.0);
  EXPECT_FALSE(found);
}

TEST(Threshold, Equation5) {
  const GaussianMixture g{{{0.5, 4, 1}, {0.5, 10, 1}, {0.1, 30, 5}}};  // o = 7
  EXPECT_NEAR(ComputeThreshold(g, 1).value, 7.0, 1e-12);
  EXPECT_NEAR(ComputeThreshold(g, 0.5).value, 5.5, 1e-12);
  EXPECT_NEAR(ComputeThreshold(g, 2).value, 10.0, 1e-12);
  EXPECT_EQ(ComputeThreshold(g, 0).value, 4.0);
  EXPECT_NEAR(ComputeThreshold(g, -0.25).value, 3.0, 1e-12);  // mu1 - |s| mu1
  EXPECT_NEAR(ComputeThreshold(g, -1).value, 0.0, 1e-12);
  EXPECT_EQ(ComputeThreshold(g, 1).note, "");
}

TEST(Threshold, DegenerateMixtures) {
  const ThresholdResult one = ComputeThreshold(GaussianMixture{{{1.0, 5, 2}}}, 1);
  EXPECT_EQ(one.crossing, 9.0);
  EXPECT_EQ(one.value, 9.0);
  EXPECT_FALSE(one.note.empty());
  const ThresholdResult none = ComputeThreshold(GaussianMixture{}, 1);
  EXPECT_TRUE(std::isnan(none.value));
}

}  // namespace
}  // namespace fbm
