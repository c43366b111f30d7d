#include "fbm/stats/streaming_tails.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace fbm {
namespace {

// Against the selection on all values, for every method, for counts from 1 to the bound, with
// ties (values on a coarse grid), NaN gaps that must be skipped, and values added in pieces.
TEST(StreamingTails, EqualsThePercentilesOfAllValues) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> z;
  for (auto method : {QuantileMethod::kLinear, QuantileMethod::kLower, QuantileMethod::kHigher, QuantileMethod::kNearest,
                      QuantileMethod::kMidpoint}) {
    for (const auto& [low, high] : {std::pair{0.5, 99.5}, std::pair{1.0, 99.0}, std::pair{0.0, 100.0}, std::pair{30.0, 40.0}}) {
      for (std::size_t bound : {1u, 2u, 7u, 200u, 3001u}) {
        for (std::size_t n : {std::size_t{1}, bound / 2 + 1, bound}) {
          const bool ties = n % 2 == 0;
          std::vector<double> values, stream;
          for (std::size_t i = 0; i < n; ++i) {
            const double v = ties ? std::round(z(rng) * 3) : z(rng);
            values.push_back(v);
            stream.push_back(v);
            if (i % 5 == 0) stream.push_back(NAN);  // a gap
          }
          StreamingTails tails;
          tails.Reset(bound + bound / 5 + 1, low, high, method);  // the bound counts slots, gaps included
          tails.Add(stream.data(), stream.size() / 2);
          tails.Add(stream.data() + stream.size() / 2, stream.size() - stream.size() / 2);
          ASSERT_EQ(tails.Count(), n);
          std::vector<double> copy = values;
          const double expected = InterPercentileRange(copy, low, high, method);
          EXPECT_EQ(tails.Range(), expected) << QuantileMethodName(method) << " " << low << "-" << high << " n " << n;
          // A non-decreasing transform of the order statistics: the ranges of the square roots.
          std::vector<double> squares, roots;
          for (double v : values) squares.push_back(v * v), roots.push_back(std::abs(v));
          StreamingTails sq;
          sq.Reset(n, low, high, method);
          sq.Add(squares.data(), squares.size());
          EXPECT_EQ(sq.Range([](double x) { return std::sqrt(x); }), InterPercentileRange(roots, low, high, method));
        }
      }
    }
  }
}

}  // namespace
}  // namespace fbm
