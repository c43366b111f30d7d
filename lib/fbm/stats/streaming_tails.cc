#include "fbm/stats/streaming_tails.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <tuple>

#include "fbm/core/error.h"
#include "fbm/stats/internal/counted_selection.h"
#include "fbm/stats/internal/select.h"

namespace fbm {

namespace {

constexpr std::size_t kChunk = 32;

// The values a tail's buffer is sized for: compaction at 4 times the kept ones, plus a chunk.
std::size_t Reserved(std::size_t keep) { return 4 * keep + kChunk; }

// Whether any of v[0..n) is below `low` or above `high` (NaN is neither), and the number of
// values that are not NaN: one vectorised pass.
[[gnu::target_clones("avx2", "default")]] bool AnyBeyond(const double* v, std::size_t n, double low, double high,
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
  std::tie(keep_small_, keep_large_) = Keeps(max_values, low, high, method);
  small_.clear();
  large_.clear();
  small_.reserve(Reserved(keep_small_));
  large_.reserve(Reserved(keep_large_));
  small_threshold_ = INFINITY;
  large_threshold_ = -INFINITY;
  seeded_ = false;
  small_candidates_ = large_candidates_ = 0;
}

std::pair<std::size_t, std::size_t> StreamingTails::Keeps(std::size_t max_values, double low, double high, QuantileMethod method) {
  // At any count n <= max_values the ranks the lower percentile needs are at most those at
  // max_values, and those the upper one needs lie at most (max_values - n) q + 1 below theirs
  // from the top: one more than the bound's own need covers every n.
  const QuantileRanks lo = RanksOfPercentile(max_values, low, method), hi = RanksOfPercentile(max_values, high, method);
  return {std::min(max_values, lo.b + 2), std::min(max_values, max_values - hi.a + 1)};
}

std::size_t StreamingTails::ReservedValues(std::size_t max_values, double low, double high, QuantileMethod method) {
  const auto [small, large] = Keeps(max_values, low, high, method);
  return Reserved(small) + Reserved(large);
}

void StreamingTails::Seed(double below, double above) {
  small_threshold_ = below;
  large_threshold_ = above;
  seeded_ = true;
}

bool StreamingTails::Exact() const {
  // A tail is exact when every value it needs was a candidate: the values beyond the seeded
  // threshold are at least as many as it keeps (so the kept ones all lie beyond it), or all
  // values were candidates.
  if (!seeded_) return true;
  const bool small_ok = small_candidates_ >= keep_small_ || small_candidates_ == count_;
  const bool large_ok = large_candidates_ >= keep_large_ || large_candidates_ == count_;
  return small_ok && large_ok;
}

void StreamingTails::Compact() {
  if (small_.size() > keep_small_) {
    internal::SelectKth(small_.data(), small_.size(), keep_small_ - 1);
    small_threshold_ = small_[keep_small_ - 1];  // the largest kept: every kept value is <= it
    small_.resize(keep_small_);
  }
  if (large_.size() > keep_large_) {
    internal::SelectKth(large_.data(), large_.size(), keep_large_ - 1, std::greater<>());
    large_threshold_ = large_[keep_large_ - 1];
    large_.resize(keep_large_);
  }
}

void StreamingTails::Add(const double* v, std::size_t n) {
  for (std::size_t start = 0; start < n; start += kChunk) {
    const std::size_t m = std::min(kChunk, n - start);
    // Values equal to a threshold change no kept order statistic: only strict candidates count.
    if (AnyBeyond(v + start, m, small_threshold_, large_threshold_, &count_)) Offer(v + start, m);
  }
}

void StreamingTails::Offer(const double* c, std::size_t m) {
  // Branch-free appends: every value is written, the size grows only for candidates.
  std::size_t ns = small_.size(), nl = large_.size();
  const std::size_t small_before = ns, large_before = nl;
  small_.resize(ns + m);
  large_.resize(nl + m);
  double* sp = small_.data();
  double* lp = large_.data();
  for (std::size_t i = 0; i < m; ++i) {
    const double x = c[i];
    sp[ns] = x;
    ns += x < small_threshold_;
    lp[nl] = x;
    nl += x > large_threshold_;
  }
  small_candidates_ += ns - small_before;
  large_candidates_ += nl - large_before;
  small_.resize(ns);
  large_.resize(nl);
  if (small_.size() >= 4 * keep_small_ || large_.size() >= 4 * keep_large_) Compact();
}

namespace {

// The j-th and (j + 1)-th of v under `before` (the latter equal to the former at the end), by one
// selection and one scan.
template <typename Vector, typename Before>
std::pair<double, double> Adjacent(Vector& v, std::size_t j, Before before) {
  internal::SelectKth(v.data(), v.size(), j, before);
  return {v[j], internal::FirstAfterKth(v.data(), v.size(), j, before)};
}

}  // namespace

std::pair<double, double> StreamingTails::OrderStatistics(std::size_t a, std::size_t b) {
  FBM_CHECK(b < count_ && (b == a || b == a + 1));
  // Every value below the keep_small_-th smallest was a candidate and was never dropped, so
  // ranks below keep_small_ of the small buffer are those of all values (when fewer values came
  // than it keeps, the buffer holds all of them); likewise from the top. A buffer of 64-8 192
  // values is counted (internal/counted_selection.h: at 400 x 30 000 buffers of 350-700 values,
  // 2.2-2.6x faster than selecting), a shorter or longer one selected.
  double x[1], y[1];
  if (b < keep_small_ || small_.size() == count_) {
    FBM_CHECK(b < small_.size());
    const internal::RankPair ranks[1] = {{a, b}};
    if (internal::CountedOrderStatistics(small_, ranks, x, y)) return {x[0], y[0]};
    const auto [xa, xa1] = Adjacent(small_, a, std::less<>());
    return {xa, b == a ? xa : xa1};
  }
  const std::size_t top_b = count_ - 1 - b, top_a = count_ - 1 - a;  // top_b <= top_a
  FBM_CHECK(top_a < large_.size());
  // The top_a-th and top_b-th largest are the large buffer's ascending ranks size - 1 - top_a and
  // size - 1 - top_b.
  const std::size_t last = large_.size() - 1;
  const internal::RankPair ranks[1] = {{last - top_a, last - top_b}};
  if (internal::CountedOrderStatistics(large_, ranks, x, y)) return {x[0], y[0]};
  const auto [xb, xb1] = Adjacent(large_, top_b, std::greater<>());
  return {b == a ? xb : xb1, xb};
}

}  // namespace fbm
