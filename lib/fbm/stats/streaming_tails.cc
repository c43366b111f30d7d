#include "fbm/stats/streaming_tails.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "fbm/core/error.h"

namespace fbm {

namespace {

constexpr std::size_t kChunk = 64;

// Whether any of v[0..n) is below `low` or above `high` (NaN is neither), and the number of
// values that are not NaN: one vectorised pass.
[[gnu::target_clones("arch=x86-64-v3", "default")]] bool AnyBeyond(const double* v, std::size_t n, double low, double high,
                                                                     std::size_t* valid) {
  std::size_t beyond = 0, count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    beyond += (v[i] < low) | (v[i] > high);
    count += v[i] == v[i];
  }
  *valid += count;
  return beyond > 0;
}

}  // namespace

void StreamingTails::Reset(std::size_t max_values, double low, double high, QuantileMethod method) {
  FBM_CHECK(max_values >= 1 && low >= 0 && low <= high && high <= 100);
  low_ = low;
  high_ = high;
  method_ = method;
  count_ = 0;
  // At any count n <= max_values the ranks the lower percentile needs are at most those at
  // max_values, and those the upper one needs lie at most (max_values - n) q + 1 below theirs
  // from the top: one more than the bound's own need covers every n.
  const QuantileRanks lo = RanksOfPercentile(max_values, low, method);
  const QuantileRanks hi = RanksOfPercentile(max_values, high, method);
  keep_small_ = std::min(max_values, lo.b + 2);
  keep_large_ = std::min(max_values, max_values - hi.a + 1);
  small_.clear();
  large_.clear();
  small_.reserve(2 * keep_small_ + kChunk);
  large_.reserve(2 * keep_large_ + kChunk);
  small_threshold_ = INFINITY;
  large_threshold_ = -INFINITY;
}

void StreamingTails::Compact() {
  if (small_.size() > keep_small_) {
    std::nth_element(small_.begin(), small_.begin() + static_cast<long>(keep_small_ - 1), small_.end());
    small_threshold_ = small_[keep_small_ - 1];  // the largest kept: every kept value is <= it
    small_.resize(keep_small_);
  }
  if (large_.size() > keep_large_) {
    std::nth_element(large_.begin(), large_.begin() + static_cast<long>(keep_large_ - 1), large_.end(), std::greater<>());
    large_threshold_ = large_[keep_large_ - 1];
    large_.resize(keep_large_);
  }
}

void StreamingTails::Add(const double* v, std::size_t n) {
  for (std::size_t start = 0; start < n; start += kChunk) {
    const std::size_t m = std::min(kChunk, n - start);
    const double* c = v + start;
    // Values equal to a threshold change no kept order statistic: only strict candidates count.
    if (!AnyBeyond(c, m, small_threshold_, large_threshold_, &count_)) continue;
    for (std::size_t i = 0; i < m; ++i) {
      if (c[i] < small_threshold_) small_.push_back(c[i]);
      if (c[i] > large_threshold_) large_.push_back(c[i]);
    }
    if (small_.size() >= 2 * keep_small_ || large_.size() >= 2 * keep_large_) Compact();
  }
}

void StreamingTails::Sort() const {
  const_cast<StreamingTails*>(this)->Compact();
  small_sorted_ = small_;
  std::sort(small_sorted_.begin(), small_sorted_.end());
  large_sorted_ = large_;
  std::sort(large_sorted_.begin(), large_sorted_.end(), std::greater<>());
}

double StreamingTails::OrderStatistic(std::size_t rank) const {
  FBM_CHECK(rank < count_);
  if (rank < small_sorted_.size()) return small_sorted_[rank];
  const std::size_t from_top = count_ - 1 - rank;
  FBM_CHECK(from_top < large_sorted_.size());
  return large_sorted_[from_top];
}

}  // namespace fbm
