#pragma once
// Selection of the k-th value (what std::nth_element does) by quickselect with branch-free
// partitions, for the short buffers of the streaming tails (pairwise_ranges.cc: a few hundred
// doubles per tail, two selections per pair and tail, 80 000 pairs at 400 markers).
// std::nth_element's partition branches on every comparison, and on values in no order half of
// those branches are mispredicted; here each element is moved unconditionally and the partition
// point advances by the comparison's result. The k-th value is a property of the values, so the
// result is the same as std::nth_element's (tested against it, ties and sorted runs included).

#include <algorithm>
#include <cstddef>
#include <utility>

namespace fbm::internal {

// Reorders v[0, n) so that v[k] is the value std::nth_element would put there under `before`
// (a strict weak order; no NaN with std::less), every v[i], i < k, is not after it and every
// v[i], i > k, not before it. k < n.
template <typename T, typename Before>
void SelectKth(T* v, std::size_t n, std::size_t k, Before before) {
  std::size_t lo = 0, hi = n;
  // Pivots from the median of three: a run of bad pivots (more rounds than a balanced split
  // needs, twice over) hands the rest to std::nth_element, whose worst case is bounded.
  int rounds_left = 8;
  for (std::size_t m = n; m > 1; m >>= 1) rounds_left += 2;
  while (hi - lo > 16) {
    if (--rounds_left < 0) {
      std::nth_element(v + lo, v + k, v + hi, before);
      return;
    }
    const std::size_t mid = lo + (hi - lo) / 2;
    T a = v[lo], b = v[mid], c = v[hi - 1];
    if (before(b, a)) std::swap(a, b);
    if (before(c, b)) b = before(c, a) ? a : c;
    const T pivot = b;
    // [lo, j) before the pivot, [j, i) not.
    std::size_t j = lo;
    for (std::size_t i = lo; i < hi; ++i) {
      const T x = v[i];
      const bool left = before(x, pivot);
      v[i] = v[j];
      v[j] = x;
      j += left;
    }
    if (k < j) {
      hi = j;
      continue;
    }
    if (j > lo) {
      lo = j;
      continue;
    }
    // Nothing is before the pivot: it is the least of [lo, hi). Gather the values equal to it
    // ([lo, e)); k among them is the pivot.
    std::size_t e = lo;
    for (std::size_t i = lo; i < hi; ++i) {
      const T x = v[i];
      const bool equal = !before(pivot, x);
      v[i] = v[e];
      v[e] = x;
      e += equal;
    }
    if (k < e) return;
    lo = e;
  }
  // Insertion sort of the last few.
  for (std::size_t i = lo + 1; i < hi; ++i) {
    const T x = v[i];
    std::size_t p = i;
    for (; p > lo && before(x, v[p - 1]); --p) v[p] = v[p - 1];
    v[p] = x;
  }
}

template <typename T>
void SelectKth(T* v, std::size_t n, std::size_t k) {
  SelectKth(v, n, k, [](const T& x, const T& y) { return x < y; });
}

// After SelectKth(v, n, k, before): the (k + 1)-th value under `before`, the first of v(k, n),
// or v[k] when k is the last. A value loop (it vectorises; no NaN under std::less).
template <typename T, typename Before>
T FirstAfterKth(const T* v, std::size_t n, std::size_t k, Before before) {
  if (k + 1 >= n) return v[k];
  T first = v[k + 1];
  for (std::size_t i = k + 2; i < n; ++i) first = before(v[i], first) ? v[i] : first;
  return first;
}

}  // namespace fbm::internal
