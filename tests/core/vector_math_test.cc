#include "fbm/core/internal/vector_math.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "fbm/core/internal/exp_value.h"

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

// The EM step's exp for non-positive arguments gives ExpValue's doubles there: against ExpArray
// (the library's build) on a million values over [-720, 0], a fine grid across the clamp at
// -708.39 where the results turn subnormal and then 0, and the edges. This file is compiled
// without FMA contraction, as the kernels are.
TEST(VectorMath, NonPositiveExpIsExpOnItsDomain) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-720.0, 0.0);
  std::vector<double> x(1 << 20);
  for (double& v : x) v = u(rng);
  for (int i = 0; i < 40001; ++i) x.push_back(-709.0 + 0.0001 * i);  // -709 .. -705
  for (int i = 0; i < 20001; ++i) x.push_back(-1e-3 * i);
  for (const double v : std::initializer_list<double>{0.0, -0.0, -5e-324, -1e-300, -708.39, std::nextafter(-708.39, 0.0), std::nextafter(-708.39, -1.0),
                         -745.2, -1e300, -INFINITY}) {
    x.push_back(v);
  }
  std::vector<double> y(x.size());
  ExpArray(x.data(), y.data(), x.size());
  int mismatches = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double e = ExpNonPositiveValue(x[i]);
    if (std::bit_cast<std::uint64_t>(e) != std::bit_cast<std::uint64_t>(y[i]) && ++mismatches <= 5) {
      ADD_FAILURE() << "exp(" << x[i] << "): " << e << " against " << y[i];
    }
  }
  EXPECT_EQ(mismatches, 0);
}

}  // namespace
}  // namespace fbm::internal
