#pragma once
// The passes of the order statistics by counting (counted_selection.h): each is one vectorised
// sweep over the values that only compares them, so the order statistics it leads to are values
// of the series, exactly those of sorting it. Compiled for AVX2 as well as the baseline (chosen
// at run time).

#include <cstddef>
#include <cstdint>

namespace fbm::internal {

// Whether all of v[0, n) are finite (n >= 1); if so their least and greatest.
bool FiniteMinMax(const double* v, std::size_t n, double* least, double* greatest);

// counts[j] = the number of v[0, n) below pivots[j], for the four pivots.
void CountBelow(const double* v, std::size_t n, const double* pivots, std::int64_t* counts);

// For each of two tails t: the greatest of v[0, n) below below[t] into *greatest_below[t]
// (-inf if none), the least at or above from[t] into least_from[t] (+inf if none), and the values
// in [low[t], high[t]) gathered, in their order, into gathered[t] with their number in count[t].
// gathered[t] must have room for that number plus 4.
void TailPass(const double* v, std::size_t n, const double* below, const double* from, const double* low, const double* high,
              double* greatest_below, double* least_from, double* const* gathered, std::size_t* count);

}  // namespace fbm::internal
