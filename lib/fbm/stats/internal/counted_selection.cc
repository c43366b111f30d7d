#include "fbm/stats/internal/counted_selection.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "fbm/core/error.h"
#include "fbm/stats/internal/rank_counts.h"
#include "fbm/stats/internal/select.h"

namespace fbm::internal {

bool CountedOrderStatistics(std::span<const double> v, std::span<const RankPair> ranks, double* x_a, double* x_b) {
  const std::size_t n = v.size();
  const int num = static_cast<int>(ranks.size());
  FBM_CHECK(num == 1 || num == 2);
  for (const RankPair& r : ranks) FBM_CHECK(r.a <= r.b && r.b <= r.a + 1 && r.b < std::max<std::size_t>(n, 1));
  if (n < kCountedMinValues || n > kCountedMaxValues) return false;
  double least, greatest;
  if (!FiniteMinMax(v.data(), n, &least, &greatest)) return false;
  constexpr double kInf = std::numeric_limits<double>::infinity(), kNaN = std::numeric_limits<double>::quiet_NaN();
  struct Bracket {
    std::int64_t a, b;                   // the ranks wanted
    double low, high;                    // [low, high): high = +inf at first
    std::int64_t below_low, below_high;  // the values below each end
    // Pivots with exactly a + 1 and b values below (NaN until found).
    double split_a = kNaN, split_b = kNaN;
    int kept_low = 0, kept_high = 0;  // passes each end has stayed while the other moved
    int unchanged = 0;                // passes in a row that left the bracket's count as it was
    bool HasA() const { return split_a == split_a; }
    bool HasB() const { return split_b == split_b; }
    bool Split() const { return a == b ? HasA() || HasB() : HasA() && HasB(); }
    bool Done() const { return Split() || below_high - below_low <= 16 || unchanged >= 2; }
  };
  Bracket t[2];
  for (int k = 0; k < num; ++k) {
    t[k].a = static_cast<std::int64_t>(ranks[static_cast<std::size_t>(k)].a);
    t[k].b = static_cast<std::int64_t>(ranks[static_cast<std::size_t>(k)].b);
    t[k].low = least;
    t[k].high = kInf;
    t[k].below_low = 0;
    t[k].below_high = static_cast<std::int64_t>(n);
  }
  // A sorted sample of 16 values, evenly spaced, for the first pivots.
  constexpr std::size_t kSample = 16;
  double sample[kSample];
  const std::size_t stride = n / kSample;
  for (std::size_t i = 0; i < kSample; ++i) {
    const double x = v[i * stride + stride / 2];
    std::size_t j = i;
    for (; j > 0 && x < sample[j - 1]; --j) sample[j] = sample[j - 1];
    sample[j] = x;
  }
  auto note = [](Bracket& q, double pivot, std::int64_t below) {
    if (below == q.a + 1) q.split_a = pivot;
    if (below == q.b) q.split_b = pivot;
    if (pivot > q.low && pivot < q.high) {
      if (below <= q.a) {
        q.low = pivot, q.below_low = below;
      } else if (below > q.b) {
        q.high = pivot, q.below_high = below;
      }
    }
  };
  for (int pass = 0; pass < 10; ++pass) {
    double pivots[4] = {-kInf, -kInf, -kInf, -kInf};  // none: nothing is below it
    bool any = false;
    for (int k = 0; k < num; ++k) {
      Bracket& q = t[k];
      if (q.Done()) continue;
      if (pass == 0) {
        const double at = (static_cast<double>(q.a) + 0.5) / static_cast<double>(n) * kSample - 0.5;
        const auto below = static_cast<std::ptrdiff_t>(std::floor(at)), above = static_cast<std::ptrdiff_t>(std::ceil(at));
        pivots[2 * k] = below >= 0 ? sample[below] : least;
        pivots[2 * k + 1] = above < static_cast<std::ptrdiff_t>(kSample) ? sample[above] : greatest;
      } else {
        // Regula falsi on the count below a pivot, aiming at a + 1 (a pivot between x_a and
        // x_b) less and more a margin. An end kept while the other moved counts as half as far
        // from the target for each such pass (the Illinois rule), so that where the values
        // crowd towards one end the pivots still close in from the other.
        const double top = q.high == kInf ? greatest : q.high;
        const double target = static_cast<double>(q.a) + 1.0, width = static_cast<double>(q.below_high - q.below_low);
        const double from = target - std::ldexp(target - static_cast<double>(q.below_low), -q.kept_low);
        const double to = target + std::ldexp(static_cast<double>(q.below_high) - target, -q.kept_high);
        const double margin = std::max(0.5, 0.1 * width);
        auto at = [&](double count) { return q.low + (top - q.low) * ((count - from) / (to - from)); };
        pivots[2 * k] = at(std::max(target - margin, from + 0.5 * (target - from)));
        pivots[2 * k + 1] = at(std::min(target + margin, to - 0.5 * (to - target)));
      }
      any = true;
    }
    if (!any) break;
    std::int64_t below[4];
    CountBelow(v.data(), n, pivots, below);
    for (int k = 0; k < num; ++k) {
      Bracket& q = t[k];
      if (pivots[2 * k] == -kInf && pivots[2 * k + 1] == -kInf) continue;
      const std::int64_t below_low = q.below_low, below_high = q.below_high;
      const double low = q.low, high = q.high;
      note(q, pivots[2 * k], below[2 * k]);
      note(q, pivots[2 * k + 1], below[2 * k + 1]);
      const bool low_moved = q.low != low, high_moved = q.high != high;
      q.kept_low = high_moved && !low_moved ? q.kept_low + 1 : 0;
      q.kept_high = low_moved && !high_moved ? q.kept_high + 1 : 0;
      // Many equal values: pivots between them move the ends but not their counts.
      q.unchanged = q.below_low == below_low && q.below_high == below_high ? q.unchanged + 1 : 0;
    }
  }
  // A bracket left with many values (the passes stopped narrowing it) may hold one value many
  // times: its least and greatest, by one pass, tell. An absent second bracket asks for nothing.
  auto wide = [](const Bracket& q) { return !q.Split() && q.below_high - q.below_low > 16; };
  double uniform[2] = {kNaN, kNaN};
  if (std::any_of(t, t + num, wide)) {
    double below[2] = {-kInf, -kInf}, from[2] = {kInf, kInf}, greatest_below[2], least_from[2], none[2] = {kInf, kInf},
           nowhere[2] = {-kInf, -kInf};
    double empty[2][4];  // room for an empty bracket's writes
    double* into[2] = {empty[0], empty[1]};
    std::size_t count[2];
    for (int k = 0; k < num; ++k) below[k] = t[k].high, from[k] = t[k].low;
    TailPass(v.data(), n, below, from, none, nowhere, greatest_below, least_from, into, count);
    for (int k = 0; k < num; ++k) {
      if (!t[k].Split() && greatest_below[k] == least_from[k]) uniform[k] = least_from[k];
    }
  }
  // The last pass: the neighbours of the split pivots, or the values of each other bracket.
  thread_local std::vector<double> gathered[2];
  double split_a[2] = {-kInf, -kInf}, split_b[2] = {kInf, kInf}, low_end[2] = {kInf, kInf}, high_end[2] = {-kInf, -kInf},
         greatest_below[2], least_from[2];
  double* into[2];
  std::size_t count[2];
  for (int k = 0; k < 2; ++k) {
    std::size_t room = 4;
    if (k < num) {
      const Bracket& q = t[k];
      const bool split = q.Split(), gather = !split && uniform[k] != uniform[k];
      split_a[k] = split && q.HasA() ? q.split_a : -kInf;
      split_b[k] = split && q.HasB() ? q.split_b : kInf;
      low_end[k] = gather ? q.low : kInf;  // else an empty bracket
      high_end[k] = gather ? q.high : -kInf;
      if (gather) room += static_cast<std::size_t>(q.below_high - q.below_low);
    }
    if (gathered[k].size() < room) gathered[k].resize(room);
    into[k] = gathered[k].data();
  }
  TailPass(v.data(), n, split_a, split_b, low_end, high_end, greatest_below, least_from, into, count);
  for (int k = 0; k < num; ++k) {
    const Bracket& b = t[k];
    if (b.Split()) {
      x_a[k] = b.HasA() ? greatest_below[k] : least_from[k];  // a == b when only split_b is known
      x_b[k] = b.a == b.b ? x_a[k] : least_from[k];
    } else if (uniform[k] == uniform[k]) {
      x_a[k] = x_b[k] = uniform[k];
    } else {
      const auto j = static_cast<std::size_t>(b.a - b.below_low);
      SelectKth(into[k], count[k], j);
      x_a[k] = into[k][j];
      x_b[k] = b.a == b.b ? x_a[k] : FirstAfterKth(into[k], count[k], j, std::less<>());
    }
  }
  return true;
}

}  // namespace fbm::internal
