#pragma once
// Sorting many doubles in linear time: the mixture fits sort every value they are given (80 000
// pairwise ranges of 400 markers), and std::sort of 80 000 doubles took 6.8 ms, a quarter of BIC
// over k = 1..6 with the paper's EM.

#include <span>

namespace fbm::internal {

// Sorts `values` ascending, as std::sort with operator< does. From kRadixSortFrom values on it is
// a least-significant-digit radix sort on the doubles' bits mapped to unsigned keys that order as
// the values (six passes of 11 bits, each skipped when all keys share its digit); below, std::sort.
// The result is one std::sort may give: the same values where no two are equal with different
// bits, i.e. unless -0.0 and +0.0 are both present (the radix sort puts -0.0 first). Values
// must not be NaN (they would be placed by their bits).
inline constexpr std::size_t kRadixSortFrom = 1024;
void SortDoubles(std::span<double> values);

}  // namespace fbm::internal
