#pragma once
// Percentiles by linear-time selection (std::nth_element), never a full sort.
//
// The default definition is numpy's default ("linear", Hyndman & Fan type 7): for n sorted
// values x_0..x_{n-1} and level p in [0, 100], h = (n - 1) p / 100 and
// Q = x_floor(h) + (h - floor(h)) (x_floor(h)+1 - x_floor(h)). The other numpy methods for
// discontinuous definitions are options.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <optional>

namespace fbm {

enum class QuantileMethod { kLinear, kLower, kHigher, kNearest, kMidpoint };

std::string_view QuantileMethodName(QuantileMethod method);
std::optional<QuantileMethod> ParseQuantileMethod(std::string_view name);

// The p-th percentile (p in [0, 100]) of `values`, which are reordered in place. `values` must
// not be empty and hold no NaN (FBM_CHECK).
double Percentile(std::span<double> values, double p, QuantileMethod method = QuantileMethod::kLinear);

// Percentile(high) - Percentile(low), computed with two selections on the same buffer
// (0 <= low <= high <= 100). Eq. (1) of the seed paper uses 0.5 and 99.5 for R^E, and 1 and 99
// for R^c.
double InterPercentileRange(std::span<double> values, double low, double high,
                            QuantileMethod method = QuantileMethod::kLinear);

// The 0-based order statistics (x_a, x_b) the p-th percentile of n values is made of under
// `method` (a == b where one suffices), and the percentile from them.
struct QuantileRanks {
  std::size_t a = 0, b = 0;
  double h = 0.0;  // (n - 1) p / 100
};
QuantileRanks RanksOfPercentile(std::size_t n, double p, QuantileMethod method);
double PercentileFromRanks(double x_a, double x_b, const QuantileRanks& ranks, QuantileMethod method);

}  // namespace fbm
