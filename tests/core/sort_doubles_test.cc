#include "fbm/core/internal/sort_doubles.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace fbm::internal {
namespace {

// The bits of each value, so that -0.0 and +0.0 (and equal values) are compared as stored.
std::vector<std::uint64_t> Bits(const std::vector<double>& v) {
  std::vector<std::uint64_t> b(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) b[i] = std::bit_cast<std::uint64_t>(v[i]);
  return b;
}

// The values' bits in ascending order of the bits: equal for two arrays that hold the same
// doubles, as stored, in any order.
std::vector<std::uint64_t> BitMultiset(const std::vector<double>& v) {
  std::vector<std::uint64_t> b = Bits(v);
  std::sort(b.begin(), b.end());
  return b;
}

// Whatever std::sort may give: the same doubles as stored (signed zeros and all) in an order
// that is ascending under <; and, where no value equals another of other bits (no -0.0 beside
// +0.0), std::sort's own result to the bit. Both sides of kRadixSortFrom: values of one sign and of
// both, wide and narrow ranges (digits all keys share are skipped), many ties, signed zeros,
// infinities, subnormals and the extremes of the double range, sorted runs both ways.
TEST(SortDoubles, OrdersAsStdSortToTheBit) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> z;
  std::uniform_int_distribution<int> small(-3, 3);
  const double tiny = std::numeric_limits<double>::denorm_min(), big = std::numeric_limits<double>::max();
  struct Kind {
    std::string name;
    std::function<double(std::size_t)> make;
  };
  const std::vector<Kind> kinds = {
      {"normal", [&](std::size_t) { return 10 + 8 * z(rng); }},
      {"positive narrow", [&](std::size_t) { return 5.0 + 1e-9 * z(rng); }},
      {"both signs wide", [&](std::size_t) { return std::ldexp(z(rng), small(rng) * 300); }},
      {"ties and zeros", [&](std::size_t) { const int s = small(rng); return s == 0 ? (z(rng) < 0 ? -0.0 : 0.0) : s * 0.5; }},
      {"specials", [&](std::size_t i) {
         const double v[] = {INFINITY, -INFINITY, tiny, -tiny, big, -big, 0.0, -0.0, 1.0, -1.0, 3 * tiny, 2.2250738585072014e-308};
         return v[i % 12] * (z(rng) < 2.0 ? 1.0 : -1.0);
       }},
      {"ascending", [&](std::size_t i) { return static_cast<double>(i) * 0.25 - 100; }},
      {"descending", [&](std::size_t i) { return 1e6 - static_cast<double>(i); }},
      {"lattice", [&](std::size_t i) { return static_cast<double>((i * 7919) % 1000); }},
  };
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{2}, kRadixSortFrom - 1, kRadixSortFrom, kRadixSortFrom + 1,
                        std::size_t{5000}, std::size_t{80000}}) {
    for (const Kind& kind : kinds) {
      std::vector<double> v(n);
      for (std::size_t i = 0; i < n; ++i) v[i] = kind.make(i);
      std::vector<double> sorted = v;
      SortDoubles(sorted);
      EXPECT_TRUE(std::is_sorted(sorted.begin(), sorted.end())) << kind.name << ", " << n << " values";
      EXPECT_EQ(BitMultiset(sorted), BitMultiset(v)) << kind.name << ", " << n << " values";
      auto zero_of_sign = [&](bool negative) {
        return std::any_of(v.begin(), v.end(), [&](double x) { return x == 0.0 && std::signbit(x) == negative; });
      };
      if (!(zero_of_sign(true) && zero_of_sign(false))) {
        std::vector<double> expected = v;
        std::sort(expected.begin(), expected.end());
        EXPECT_EQ(Bits(sorted), Bits(expected)) << kind.name << ", " << n << " values";
      }
    }
  }
}

}  // namespace
}  // namespace fbm::internal
