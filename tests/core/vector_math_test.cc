#include "fbm/core/internal/vector_math.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace fbm::internal {
namespace {

// Against std::exp: within 2 ulp over the whole normal range (1 million uniform values and a fine
// grid where log-densities live), 0 below the normal range, inf above, NaN for NaN; the
// difference form equals exp of the difference.
TEST(VectorMath, ExpMatchesStdExp) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-708.0, 709.7);
  std::vector<double> x(1 << 20);
  for (double& v : x) v = u(rng);
  for (int i = 0; i < 20001; ++i) x[i] = -50.0 + 0.005 * i;
  x.push_back(0.0);
  x.push_back(-0.0);
  x.push_back(1e-300);
  std::vector<double> y(x.size());
  ExpArray(x.data(), y.data(), x.size());
  double worst = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double e = std::exp(x[i]);
    const double ulp = std::nextafter(e, INFINITY) - e;
    worst = std::max(worst, std::abs(y[i] - e) / ulp);
  }
  EXPECT_LE(worst, 2.0);
  EXPECT_EQ(y[x.size() - 3], 1.0);
  const double special[] = {-800.0, -709.0, 710.0, INFINITY, -INFINITY, std::numeric_limits<double>::quiet_NaN()};
  double out[6];
  ExpArray(special, out, 6);
  EXPECT_EQ(out[0], 0.0);
  EXPECT_EQ(out[1], 0.0);
  EXPECT_EQ(out[2], INFINITY);
  EXPECT_EQ(out[3], INFINITY);
  EXPECT_EQ(out[4], 0.0);
  EXPECT_TRUE(std::isnan(out[5]));
  std::vector<double> shift(x.size(), 3.25), z(x.size()), diff(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) diff[i] = x[i] - shift[i];
  ExpDifferenceArray(x.data(), shift.data(), z.data(), x.size());
  ExpArray(diff.data(), diff.data(), diff.size());  // in place
  EXPECT_EQ(z, diff);
  // The same doubles however many lanes compute them (the AVX-512, AVX2 and baseline clones run
  // the same operations, without FMA): each value alone equals its value within the array.
  for (std::size_t i = 0; i < 20001; i += 7) {
    double alone = 0;
    ExpArray(&x[i], &alone, 1);
    ASSERT_EQ(alone, y[i]) << x[i];
  }
}

}  // namespace
}  // namespace fbm::internal
