#pragma once
// Exact outer percentiles of a stream of values, keeping only its two tails.
//
// The paper's ranges need P0.5 and P99.5 (R^E) and P1 and P99 (R^c) of each pair's series: only
// the extreme 0.5-1 % of the values decide them. Given an upper bound on the number of values,
// each tail keeps as many values as the percentiles can need at that bound (RanksOfPercentile)
// and a threshold, the largest of the kept small values (smallest of the kept large ones): a
// value beyond it is appended to a buffer, and when the buffer is three times the kept part a
// selection (nth_element) keeps the best again and renews the threshold. Time series trend, so
// heaps would take many insertions; this costs O(1) per candidate, and chunks of values with no
// candidate are passed over by one vectorised test. NaN values are skipped (they stand for
// missing samples) and not counted. The result is exactly that of sorting the values
// (InterPercentileRange, numpy's methods), for any count up to the bound.

#include <cmath>
#include <cstddef>
#include <memory_resource>
#include <utility>
#include <vector>

#include "fbm/core/internal/parallel.h"
#include "fbm/stats/quantile.h"

namespace fbm {

class StreamingTails {
 public:
  // The buffers come from `memory` (the heap by default): a caller that keeps many tails can
  // place them together (internal::HugePageResource). Copies use the default resource.
  explicit StreamingTails(std::pmr::memory_resource* memory = std::pmr::get_default_resource()) : small_(memory), large_(memory) {}
  // Sizes the heaps for at most `max_values` values and the levels low <= high (percent).
  void Reset(std::size_t max_values, double low, double high, QuantileMethod method);
  // The doubles Reset reserves for these arguments (both tails), for a caller that sizes the
  // memory of many tails at once.
  static std::size_t ReservedValues(std::size_t max_values, double low, double high, QuantileMethod method);
  // Starts the thresholds at `below` and `above` instead of -inf / +inf (an estimate, e.g. from
  // a sample of the series): values between them are never kept. Exact() says afterwards
  // whether the estimate was safe: at least as many values fell beyond each as that tail keeps.
  void Seed(double below, double above);
  // Adds values[0..n); NaN entries are skipped.
  void Add(const double* values, std::size_t n);
  // The two halves of Add for callers that filter: `n` more values were seen (counted, not
  // stored), and some of them, which may be candidates, are offered; a value not offered must
  // lie within [SmallThreshold(), LargeThreshold()] as they were when it was seen.
  void AddCount(std::size_t n) { count_ += n; }
  void Offer(const double* values, std::size_t n);
  double SmallThreshold() const { return small_threshold_; }
  double LargeThreshold() const { return large_threshold_; }
  // False when a seeded threshold proved too tight (then Range() may be wrong: start again
  // unseeded); always true unseeded.
  bool Exact() const;
  // How many values each tail keeps.
  std::size_t KeptSmall() const { return keep_small_; }
  std::size_t KeptLarge() const { return keep_large_; }
  std::size_t Count() const { return count_; }
  // Percentile(high) - Percentile(low) of the values added; `transform` is applied to each
  // order statistic first (a non-decreasing function: the ranks are unchanged, e.g. the square
  // root when squared distances were added). Count() >= 1.
  // Reorders the kept values (call after the last Add).
  template <typename Transform>
  double Range(Transform transform);
  double Range() {
    return Range([](double x) { return x; });
  }

 private:
  // The order statistics of ranks a and b (b == a or a + 1, 0-based ascending) of all values
  // added, by selection within the tail that holds them.
  std::pair<double, double> OrderStatistics(std::size_t a, std::size_t b);
  void Compact();  // both tails back to their kept size
  // How many values each tail keeps for these arguments of Reset.
  static std::pair<std::size_t, std::size_t> Keeps(std::size_t max_values, double low, double high, QuantileMethod method);

  double low_ = 0, high_ = 100;
  QuantileMethod method_ = QuantileMethod::kLinear;
  std::size_t count_ = 0;
  std::size_t keep_small_ = 0, keep_large_ = 0;
  // The kept values and candidates; a candidate beats the threshold. Until the first
  // compaction the thresholds are infinite and every value is a candidate.
  // Default-initialising: Offer grows them by a whole chunk before it knows how many stay.
  std::vector<double, internal::DefaultInitPmrAllocator<double>> small_, large_;
  double small_threshold_ = INFINITY, large_threshold_ = -INFINITY;
  bool seeded_ = false;
  std::size_t small_candidates_ = 0, large_candidates_ = 0;  // appended since Reset
};

template <typename Transform>
double StreamingTails::Range(Transform transform) {
  const QuantileRanks lo = RanksOfPercentile(count_, low_, method_), hi = RanksOfPercentile(count_, high_, method_);
  const auto [lo_a, lo_b] = OrderStatistics(lo.a, lo.b);
  const auto [hi_a, hi_b] = OrderStatistics(hi.a, hi.b);
  const double q_lo = PercentileFromRanks(transform(lo_a), transform(lo_b), lo, method_);
  const double q_hi = PercentileFromRanks(transform(hi_a), transform(hi_b), hi, method_);
  return q_hi - q_lo;
}

}  // namespace fbm
