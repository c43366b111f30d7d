#include "fbm/stats/quantile.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <vector>

#include "fbm/core/error.h"
#include "fbm/stats/internal/counted_selection.h"
#include "fbm/stats/internal/select.h"
#include "fbm/stats/streaming_tails.h"

namespace fbm {
namespace {

// The k-th smallest of values[from, n) after a selection on [from, n) (the branch-free
// quickselect: the same value as std::nth_element, about twice as fast on values in no order).
// Elements before `from` are all <= those after, as left by an earlier selection.
double Select(std::span<double> v, std::size_t from, std::size_t k) {
  internal::SelectKth(v.data() + from, v.size() - from, k - from);
  return v[k];
}

// The percentile, with `from` the start of the part of v not yet known to be below it.
double PercentileFrom(std::span<double> v, std::size_t from, double p, QuantileMethod method, std::size_t* lo_index) {
  const std::size_t n = v.size();
  const double h = (static_cast<double>(n) - 1.0) * p / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const double frac = h - static_cast<double>(lo);
  *lo_index = lo;
  auto at_lo = [&] { return Select(v, std::min(from, lo), lo); };
  // After selecting lo, the smallest element of (lo, n) is x_{lo+1}.
  auto next = [&] { return internal::FirstAfterKth(v.data(), n, lo, std::less<>()); };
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

// Both tails in one pass by the streaming tails of the pairwise ranges (exact), when the two
// percentiles need few order statistics.
bool TailRanges(std::span<const double> v, double low, double high, QuantileMethod method, double* result) {
  const std::size_t n = v.size();
  const QuantileRanks lo = RanksOfPercentile(n, low, method), hi = RanksOfPercentile(n, high, method);
  const std::size_t small = lo.b + 1, large = n - hi.a;  // ranks 0..lo.b and hi.a..n-1
  if (small + large > n / 4 || small == 0 || large == 0) return false;
  thread_local StreamingTails tails;  // keeps its buffers from call to call
  tails.Reset(n, low, high, method);
  tails.Add(v.data(), n);
  *result = tails.Range();
  return true;
}

// A percentile of a long series by a bracket: the order statistics it is made of lie, all but
// surely, between two values of an evenly spaced sample of the series (the sample ranks of the
// wanted rank, widened by 4 sd of a sample rank and 4). One pass counts the values below the
// bracket and gathers those inside it (a tenth of them at the median), and the selection among
// those gives the same order statistics: they are values of the series. False, with nothing
// computed, when the series is short or the sample misled (the wanted ranks outside the
// bracket; the caller selects on all values then).
constexpr std::size_t kBracketMinValues = 8192, kBracketSample = 1024;
bool BracketedPercentile(std::span<const double> v, double p, QuantileMethod method, double* result) {
  const std::size_t n = v.size();
  if (n < kBracketMinValues) return false;
  const QuantileRanks ranks = RanksOfPercentile(n, p, method);
  thread_local std::vector<double> sample, inside;  // kept from call to call
  sample.resize(kBracketSample);
  const std::size_t stride = n / kBracketSample;
  for (std::size_t i = 0; i < kBracketSample; ++i) sample[i] = v[i * stride + stride / 2];
  const double q = static_cast<double>(ranks.a) / static_cast<double>(n - 1);
  const double centre = q * static_cast<double>(kBracketSample - 1);
  const double margin = 4.0 * std::sqrt(static_cast<double>(kBracketSample) * q * (1.0 - q)) + 4.0;
  const double lo_rank = std::floor(centre - margin), hi_rank = std::ceil(centre + margin);
  double low = -std::numeric_limits<double>::infinity(), high = std::numeric_limits<double>::infinity();
  if (lo_rank >= 0) {
    internal::SelectKth(sample.data(), kBracketSample, static_cast<std::size_t>(lo_rank));
    low = sample[static_cast<std::size_t>(lo_rank)];
  }
  if (hi_rank <= static_cast<double>(kBracketSample - 1)) {
    internal::SelectKth(sample.data(), kBracketSample, static_cast<std::size_t>(hi_rank));
    high = sample[static_cast<std::size_t>(hi_rank)];
  }
  if (inside.size() < n) inside.resize(n);
  std::size_t below = 0, m = 0;
  for (std::size_t i = 0; i < n; ++i) {  // branch-free: every value is written, kept or not
    const double x = v[i];
    inside[m] = x;
    m += (x >= low) & (x <= high);
    below += x < low;
  }
  if (below > ranks.a || ranks.b >= below + m) return false;
  const std::size_t a = ranks.a - below;
  internal::SelectKth(inside.data(), m, a);
  const double xa = inside[a];
  const double xb = ranks.b == ranks.a ? xa : internal::FirstAfterKth(inside.data(), m, a, std::less<>());
  *result = PercentileFromRanks(xa, xb, ranks, method);
  return true;
}

// Both percentiles of a shorter series by counting (internal/counted_selection.h).
// The floor search's lowest heights over 300-600 frames and a marker's coordinates are time
// series, which trend: there the streaming tails take many candidates and selections, and this
// is 2.4-4.6x faster (P10-P90 of the lattice's 4 000 directions on four real captures: 0.7-1.3
// against 1.7-5.8 us a direction; P1-P99 of the dense human's coordinates, 4 000 frames: 8.1
// against 12.6 us). On random walks and sorted runs of 450-8 192 values it was 1.2-3.7x faster;
// on values in no order 1.1-1.8x at P10-P90, and at P1-P99 0.9-1.2x for normal values and
// 0.6-0.9x for heavy tails and many ties, where few values are ever candidates of the tails.
bool CountedRange(std::span<const double> v, double low, double high, QuantileMethod method, double* result) {
  if (v.size() < internal::kCountedMinValues || v.size() > internal::kCountedMaxValues) return false;
  const QuantileRanks lo = RanksOfPercentile(v.size(), low, method), hi = RanksOfPercentile(v.size(), high, method);
  const internal::RankPair ranks[2] = {{lo.a, lo.b}, {hi.a, hi.b}};
  double xa[2], xb[2];
  if (!internal::CountedOrderStatistics(v, ranks, xa, xb)) return false;
  *result = PercentileFromRanks(xa[1], xb[1], hi, method) - PercentileFromRanks(xa[0], xb[0], lo, method);
  return true;
}

}  // namespace

QuantileRanks RanksOfPercentile(std::size_t n, double p, QuantileMethod method) {
  QuantileRanks r;
  r.h = (static_cast<double>(n) - 1.0) * p / 100.0;
  if (method == QuantileMethod::kNearest) {
    r.a = r.b = static_cast<std::size_t>(std::nearbyint(r.h));  // numpy rounds half to even
    return r;
  }
  r.a = static_cast<std::size_t>(std::floor(r.h));
  r.b = std::min(r.a + 1, n - 1);
  return r;
}

double PercentileFromRanks(double a, double b, const QuantileRanks& ranks, QuantileMethod method) {
  const double frac = ranks.h - std::floor(ranks.h);
  switch (method) {
    case QuantileMethod::kLower: return a;
    case QuantileMethod::kHigher: return frac > 0 ? b : a;
    case QuantileMethod::kNearest: return a;
    case QuantileMethod::kMidpoint: return frac > 0 ? 0.5 * (a + b) : a;
    case QuantileMethod::kLinear: return frac > 0 ? a + frac * (b - a) : a;
  }
  FBM_CHECK(false);
}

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
  if (double r; BracketedPercentile(values, p, method, &r)) return r;
  std::size_t lo;
  return PercentileFrom(values, 0, p, method, &lo);
}

double InterPercentileRange(std::span<double> values, double low, double high, QuantileMethod method) {
  FBM_CHECK(!values.empty());
  FBM_CHECK(low >= 0.0 && low <= high && high <= 100.0);
  if (double r; CountedRange(values, low, high, method, &r)) return r;
  // Outer percentiles of long series (the paper's 0.5/99.5 and 1/99) touch few order
  // statistics: select both tails in one pass instead of two partitions.
  if (double r; TailRanges(values, low, high, method, &r)) return r;
  std::size_t lo_index;
  const double q_low = PercentileFrom(values, 0, low, method, &lo_index);
  // Everything at or after lo_index is >= q_low's order statistic: select high within it.
  std::size_t unused;
  const double q_high = PercentileFrom(values, lo_index, high, method, &unused);
  return q_high - q_low;
}

}  // namespace fbm
