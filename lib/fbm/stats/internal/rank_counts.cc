#include "fbm/stats/internal/rank_counts.h"

#include <cstring>
#include <limits>

namespace fbm::internal {
namespace {

// Four doubles and four 64-bit lanes as GCC vectors: the comparisons become vector blends and
// masks (the compiler leaves a min/max reduction over doubles scalar: it may not reorder it).
typedef double Doubles __attribute__((vector_size(32)));
typedef long long Lanes __attribute__((vector_size(32)));

}  // namespace

[[gnu::target_clones("avx2", "default")]] bool FiniteMinMax(const double* v, std::size_t n, double* least, double* greatest) {
  Doubles lo = {v[0], v[0], v[0], v[0]}, hi = lo;
  Lanes bad = {0, 0, 0, 0};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    Doubles x;
    std::memcpy(&x, v + i, sizeof x);
    lo = x < lo ? x : lo;
    hi = x > hi ? x : hi;
    const Doubles zero = x - x;  // NaN for NaN and infinities
    bad |= zero != zero;
  }
  double l = lo[0], h = hi[0];
  bool any_bad = (bad[0] | bad[1] | bad[2] | bad[3]) != 0;
  for (int j = 1; j < 4; ++j) {
    l = lo[j] < l ? lo[j] : l;
    h = hi[j] > h ? hi[j] : h;
  }
  for (; i < n; ++i) {
    const double x = v[i];
    l = x < l ? x : l;
    h = x > h ? x : h;
    any_bad = any_bad || !(x - x == 0.0);
  }
  *least = l;
  *greatest = h;
  return !any_bad;
}

[[gnu::target_clones("avx2", "default")]] void CountBelow(const double* v, std::size_t n, const double* pivots, std::int64_t* counts) {
  std::int64_t c0 = 0, c1 = 0, c2 = 0, c3 = 0;
  const double p0 = pivots[0], p1 = pivots[1], p2 = pivots[2], p3 = pivots[3];
  for (std::size_t i = 0; i < n; ++i) {
    const double x = v[i];
    c0 += x < p0;
    c1 += x < p1;
    c2 += x < p2;
    c3 += x < p3;
  }
  counts[0] = c0;
  counts[1] = c1;
  counts[2] = c2;
  counts[3] = c3;
}

namespace {

// TailPass's loop; without `kNeighbours` (no split pivot) only the gathering.
template <bool kNeighbours>
[[gnu::always_inline]] inline void TailLoop(const double* v, std::size_t n, const double* below, const double* from, const double* low,
                                            const double* high, double* greatest_below, double* least_from, double* const* gathered,
                                            std::size_t* count) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Doubles gb0 = {-kInf, -kInf, -kInf, -kInf}, gb1 = gb0, lf0 = {kInf, kInf, kInf, kInf}, lf1 = lf0;
  const double b0 = below[0], b1 = below[1], f0 = from[0], f1 = from[1];
  const double l0 = low[0], h0 = high[0], l1 = low[1], h1 = high[1];
  double* g0 = gathered[0];
  double* g1 = gathered[1];
  std::size_t k0 = 0, k1 = 0, i = 0;
  // Branch-free appends: every value is written, the count grows only for those kept.
  auto gather = [&](double y) {
    g0[k0] = y;
    k0 += (y >= l0) & (y < h0);
    g1[k1] = y;
    k1 += (y >= l1) & (y < h1);
  };
  for (; i + 4 <= n; i += 4) {
    Doubles x;
    std::memcpy(&x, v + i, sizeof x);
    if constexpr (kNeighbours) {
      gb0 = ((x < b0) & (x > gb0)) ? x : gb0;
      gb1 = ((x < b1) & (x > gb1)) ? x : gb1;
      lf0 = ((x >= f0) & (x < lf0)) ? x : lf0;
      lf1 = ((x >= f1) & (x < lf1)) ? x : lf1;
    }
    const Lanes in = ((x >= l0) & (x < h0)) | ((x >= l1) & (x < h1));
    if ((in[0] | in[1] | in[2] | in[3]) != 0) {
      for (int j = 0; j < 4; ++j) gather(x[j]);
    }
  }
  double r0 = -kInf, r1 = -kInf, s0 = kInf, s1 = kInf;
  for (int j = 0; j < 4; ++j) {
    r0 = gb0[j] > r0 ? gb0[j] : r0;
    r1 = gb1[j] > r1 ? gb1[j] : r1;
    s0 = lf0[j] < s0 ? lf0[j] : s0;
    s1 = lf1[j] < s1 ? lf1[j] : s1;
  }
  for (; i < n; ++i) {
    const double y = v[i];
    if (y < b0 && y > r0) r0 = y;
    if (y < b1 && y > r1) r1 = y;
    if (y >= f0 && y < s0) s0 = y;
    if (y >= f1 && y < s1) s1 = y;
    gather(y);
  }
  greatest_below[0] = r0;
  greatest_below[1] = r1;
  least_from[0] = s0;
  least_from[1] = s1;
  count[0] = k0;
  count[1] = k1;
}

}  // namespace

// Most calls only gather (62 % of the floor search's): their loop leaves out the neighbours'.
[[gnu::target_clones("avx2", "default")]] void TailPass(const double* v, std::size_t n, const double* below, const double* from,
                                                        const double* low, const double* high, double* greatest_below,
                                                        double* least_from, double* const* gathered, std::size_t* count) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (below[0] == -kInf && below[1] == -kInf && from[0] == kInf && from[1] == kInf) {
    TailLoop<false>(v, n, below, from, low, high, greatest_below, least_from, gathered, count);
  } else {
    TailLoop<true>(v, n, below, from, low, high, greatest_below, least_from, gathered, count);
  }
}

}  // namespace fbm::internal
