#include "fbm/stats/quantile.h"

#include <algorithm>
#include <cmath>

#include "fbm/core/error.h"

namespace fbm {
namespace {

// The k-th smallest of values[from, n) after nth_element on [from, n). Elements before `from`
// are all <= those after, as left by an earlier selection.
double Select(std::span<double> v, std::size_t from, std::size_t k) {
  std::nth_element(v.begin() + static_cast<long>(from), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

// The percentile, with `from` the start of the part of v not yet known to be below it.
double PercentileFrom(std::span<double> v, std::size_t from, double p, QuantileMethod method, std::size_t* lo_index) {
  const std::size_t n = v.size();
  const double h = (static_cast<double>(n) - 1.0) * p / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, n - 1);
  const double frac = h - static_cast<double>(lo);
  *lo_index = lo;
  auto at_lo = [&] { return Select(v, std::min(from, lo), lo); };
  // After selecting lo, the smallest element of (lo, n) is x_{lo+1}.
  auto next = [&] { return hi == lo ? v[lo] : *std::min_element(v.begin() + static_cast<long>(lo) + 1, v.end()); };
  switch (method) {
    case QuantileMethod::kLower: return at_lo();
    case QuantileMethod::kHigher: {
      const double a = at_lo();
      return frac > 0 ? next() : a;
    }
    case QuantileMethod::kNearest: {
      // numpy rounds half to even on the index
      const double r = std::nearbyint(h);
      const auto k = static_cast<std::size_t>(r);
      *lo_index = k;
      return Select(v, std::min(from, k), k);
    }
    case QuantileMethod::kMidpoint: {
      const double a = at_lo();
      return frac > 0 ? 0.5 * (a + next()) : a;
    }
    case QuantileMethod::kLinear: {
      const double a = at_lo();
      return frac > 0 ? a + frac * (next() - a) : a;
    }
  }
  FBM_CHECK(false);
}

}  // namespace

std::string_view QuantileMethodName(QuantileMethod m) {
  switch (m) {
    case QuantileMethod::kLinear: return "linear";
    case QuantileMethod::kLower: return "lower";
    case QuantileMethod::kHigher: return "higher";
    case QuantileMethod::kNearest: return "nearest";
    case QuantileMethod::kMidpoint: return "midpoint";
  }
  return "?";
}

std::optional<QuantileMethod> ParseQuantileMethod(std::string_view name) {
  for (auto m : {QuantileMethod::kLinear, QuantileMethod::kLower, QuantileMethod::kHigher, QuantileMethod::kNearest,
                 QuantileMethod::kMidpoint}) {
    if (QuantileMethodName(m) == name) return m;
  }
  return std::nullopt;
}

double Percentile(std::span<double> values, double p, QuantileMethod method) {
  FBM_CHECK(!values.empty());
  FBM_CHECK(p >= 0.0 && p <= 100.0);
  std::size_t lo;
  return PercentileFrom(values, 0, p, method, &lo);
}

double InterPercentileRange(std::span<double> values, double low, double high, QuantileMethod method) {
  FBM_CHECK(!values.empty());
  FBM_CHECK(low >= 0.0 && low <= high && high <= 100.0);
  std::size_t lo_index;
  const double q_low = PercentileFrom(values, 0, low, method, &lo_index);
  // Everything at or after lo_index is >= q_low's order statistic: select high within it.
  std::size_t unused;
  const double q_high = PercentileFrom(values, lo_index, high, method, &unused);
  return q_high - q_low;
}

}  // namespace fbm
