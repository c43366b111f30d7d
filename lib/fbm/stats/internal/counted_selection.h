#pragma once
// Order statistics of a shorter series by counting instead of reordering: the percentiles of
// 64-8 192 values (quantile.cc) and the streaming tails' last selections (streaming_tails.cc).
//
// For each pair of wanted ranks a and b (b = a + 1, or b = a), a bracket [L, U) holds x_a and x_b:
// at most a values are below L and more than b below U. Each pass counts the values below four
// pivots, two per bracket: the first pass at two values of a sorted sample of 16, the next by
// regula falsi on the counts across the bracket (with the Illinois rule, so that values crowding
// towards one end do not stall it). A pivot with exactly a + 1 values below it has x_a as the
// greatest value below it, one with exactly b below it x_b as the least at or above it: a last
// pass finds those, or gathers a bracket's values (at most 16, or what is left when passes stop
// narrowing it) to select among them. A bracket left with many values is first checked for
// holding one value only (many equal values), by its least and greatest. Every step compares the
// values themselves, so the order statistics are those of sorting them; the values are not
// reordered.

#include <cstddef>
#include <span>

namespace fbm::internal {

// 0-based ranks in ascending order; b == a or b == a + 1, both below the number of values.
struct RankPair {
  std::size_t a, b;
};

inline constexpr std::size_t kCountedMinValues = 64, kCountedMaxValues = 8192;

// x_a[k] and x_b[k], the order statistics of v of ranks[k].a and ranks[k].b, for one or two
// pairs of ranks. False, with nothing computed, for fewer than kCountedMinValues or more than
// kCountedMaxValues values, or when one is not finite (NaN or an infinity): the caller's other
// ways handle those.
bool CountedOrderStatistics(std::span<const double> v, std::span<const RankPair> ranks, double* x_a, double* x_b);

}  // namespace fbm::internal
