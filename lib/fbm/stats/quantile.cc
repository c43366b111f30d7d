#include "fbm/stats/quantile.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "fbm/core/error.h"
#include "fbm/stats/internal/rank_counts.h"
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

// Both percentiles of a shorter series by counting. For each percentile's order statistics x_a
// and x_b (b = a + 1, or b = a), a bracket [L, U) holds them: at most a values are below L and
// more than b below U. Each pass counts the values below four pivots, two per percentile: the
// first pass at two values of a sorted sample of 16, the next by regula falsi on the counts
// across the bracket (with the Illinois rule, so that values crowding towards one end do not
// stall it). A pivot with exactly a + 1 values below it has x_a as the greatest value below it,
// one with exactly b below it x_b as the least at or above it: a last pass finds those, or
// gathers a bracket's values (at most 16, or what is left when passes stop narrowing it) to
// select among them. A bracket left with many values is first checked for holding one value
// only (many equal values), by its least and greatest. Every step compares the values
// themselves, so the order statistics are those of sorting them. False, with nothing computed,
// when a value is not finite (NaN, the missing samples StreamingTails skips, or an infinity):
// the caller's other ways handle those.
// The floor search's lowest heights over 300-600 frames and a marker's coordinates are time
// series, which trend: there the streaming tails take many candidates and selections, and this
// is 2.4-4.6x faster (P10-P90 of the lattice's 4 000 directions on four real captures: 0.7-1.3
// against 1.7-5.8 us a direction; P1-P99 of the dense human's coordinates, 4 000 frames: 8.1
// against 12.6 us). On random walks and sorted runs of 450-8 192 values it was 1.2-3.7x faster;
// on values in no order 1.1-1.8x at P10-P90, and at P1-P99 0.9-1.2x for normal values and
// 0.6-0.9x for heavy tails and many ties, where few values are ever candidates of the tails.
constexpr std::size_t kCountedMinValues = 64, kCountedMaxValues = 8192;
bool CountedRange(std::span<const double> v, double low, double high, QuantileMethod method, double* result) {
  const std::size_t n = v.size();
  if (n < kCountedMinValues || n > kCountedMaxValues) return false;
  double least, greatest;
  if (!internal::FiniteMinMax(v.data(), n, &least, &greatest)) return false;
  constexpr double kInf = std::numeric_limits<double>::infinity(), kNaN = std::numeric_limits<double>::quiet_NaN();
  const QuantileRanks ranks[2] = {RanksOfPercentile(n, low, method), RanksOfPercentile(n, high, method)};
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
  for (int k = 0; k < 2; ++k) {
    t[k].a = static_cast<std::int64_t>(ranks[k].a);
    t[k].b = static_cast<std::int64_t>(ranks[k].b);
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
    double pivots[4];
    bool any = false;
    for (int k = 0; k < 2; ++k) {
      Bracket& q = t[k];
      pivots[2 * k] = pivots[2 * k + 1] = -kInf;  // none: nothing is below it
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
    internal::CountBelow(v.data(), n, pivots, below);
    for (int k = 0; k < 2; ++k) {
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
  // times: its least and greatest, by one pass, tell.
  double uniform[2] = {kNaN, kNaN};
  if (std::any_of(t, t + 2, [](const Bracket& q) { return !q.Split() && q.below_high - q.below_low > 16; })) {
    double below[2], from[2], greatest_below[2], least_from[2], none[2] = {kInf, kInf}, nowhere[2] = {-kInf, -kInf};
    double empty[2][4];  // room for an empty bracket's writes
    double* into[2] = {empty[0], empty[1]};
    std::size_t count[2];
    for (int k = 0; k < 2; ++k) below[k] = t[k].high, from[k] = t[k].low;
    internal::TailPass(v.data(), n, below, from, none, nowhere, greatest_below, least_from, into, count);
    for (int k = 0; k < 2; ++k) {
      if (!t[k].Split() && greatest_below[k] == least_from[k]) uniform[k] = least_from[k];
    }
  }
  // The last pass: the neighbours of the split pivots, or the values of each other bracket.
  thread_local std::vector<double> gathered[2];
  double split_a[2], split_b[2], low_end[2], high_end[2], greatest_below[2], least_from[2];
  double* into[2];
  std::size_t count[2];
  for (int k = 0; k < 2; ++k) {
    const Bracket& q = t[k];
    const bool split = q.Split(), gather = !split && uniform[k] != uniform[k];
    split_a[k] = split && q.HasA() ? q.split_a : -kInf;
    split_b[k] = split && q.HasB() ? q.split_b : kInf;
    low_end[k] = gather ? q.low : kInf;  // else an empty bracket
    high_end[k] = gather ? q.high : -kInf;
    const std::size_t room = gather ? static_cast<std::size_t>(q.below_high - q.below_low) + 4 : 4;
    if (gathered[k].size() < room) gathered[k].resize(room);
    into[k] = gathered[k].data();
  }
  internal::TailPass(v.data(), n, split_a, split_b, low_end, high_end, greatest_below, least_from, into, count);
  double q[2];
  for (int k = 0; k < 2; ++k) {
    const Bracket& b = t[k];
    double xa, xb;
    if (b.Split()) {
      xa = b.HasA() ? greatest_below[k] : least_from[k];  // a == b when only split_b is known
      xb = b.a == b.b ? xa : least_from[k];
    } else if (uniform[k] == uniform[k]) {
      xa = xb = uniform[k];
    } else {
      const auto j = static_cast<std::size_t>(b.a - b.below_low);
      internal::SelectKth(into[k], count[k], j);
      xa = into[k][j];
      xb = b.a == b.b ? xa : internal::FirstAfterKth(into[k], count[k], j, std::less<>());
    }
    q[k] = PercentileFromRanks(xa, xb, ranks[k], method);
  }
  *result = q[1] - q[0];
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
