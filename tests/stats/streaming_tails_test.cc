#include "fbm/stats/streaming_tails.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory_resource>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "fbm/core/internal/parallel.h"
#include "fbm/stats/internal/select.h"

namespace fbm {
namespace {

// The branch-free selection the tails use against std::nth_element, by the value at k and the
// partition around it, on values in no order, few distinct values (ties), all equal, sorted both
// ways, and an organ pipe (a median-of-three killer for naive pivots), for every k of short
// arrays and sampled k of long ones, in both orders; and the value after the k-th (FirstAfterKth).
TEST(SelectKth, AgreesWithNthElement) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> z;
  auto check = [](std::vector<double> v, std::size_t k, bool ascending) {
    std::vector<double> reference = v;
    if (ascending) {
      std::nth_element(reference.begin(), reference.begin() + static_cast<long>(k), reference.end());
      internal::SelectKth(v.data(), v.size(), k);
    } else {
      std::nth_element(reference.begin(), reference.begin() + static_cast<long>(k), reference.end(), std::greater<>());
      internal::SelectKth(v.data(), v.size(), k, std::greater<>());
    }
    ASSERT_EQ(v[k], reference[k]) << "n " << v.size() << " k " << k;
    // The next value in that order: the sorted reference's (k + 1)-th, or the k-th at the end.
    std::vector<double> in_order = reference;
    if (ascending) {
      std::sort(in_order.begin(), in_order.end());
    } else {
      std::sort(in_order.begin(), in_order.end(), std::greater<>());
    }
    const double next = ascending ? internal::FirstAfterKth(v.data(), v.size(), k, std::less<>())
                                  : internal::FirstAfterKth(v.data(), v.size(), k, std::greater<>());
    ASSERT_EQ(next, in_order[std::min(k + 1, v.size() - 1)]) << "n " << v.size() << " k " << k;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i < k) {
        ASSERT_TRUE(ascending ? v[i] <= v[k] : v[i] >= v[k]) << i;
      } else if (i > k) {
        ASSERT_TRUE(ascending ? v[i] >= v[k] : v[i] <= v[k]) << i;
      }
    }
    std::sort(v.begin(), v.end());
    std::sort(reference.begin(), reference.end());
    ASSERT_EQ(v, reference);  // a permutation of the input
  };
  for (std::size_t n : {1u, 2u, 3u, 16u, 17u, 18u, 33u, 100u, 607u, 5000u}) {
    for (int kind = 0; kind < 6; ++kind) {
      std::vector<double> v(n);
      for (std::size_t i = 0; i < n; ++i) {
        switch (kind) {
          case 0: v[i] = z(rng); break;
          case 1: v[i] = std::round(z(rng)); break;
          case 2: v[i] = 4.0; break;
          case 3: v[i] = static_cast<double>(i); break;
          case 4: v[i] = -static_cast<double>(i); break;
          default: v[i] = static_cast<double>(std::min(i, n - 1 - i)); break;
        }
      }
      const std::size_t step = n <= 100 ? 1 : n / 37;
      for (std::size_t k = 0; k < n; k += step) {
        check(v, k, true);
        check(v, k, false);
      }
      check(v, n - 1, true);
    }
  }
}

// Against the selection on all values, for every method, for counts from 1 to the bound, with
// ties (values on a coarse grid), NaN gaps that must be skipped, and values added in pieces.
TEST(StreamingTails, EqualsThePercentilesOfAllValues) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> z;
  for (auto method : {QuantileMethod::kLinear, QuantileMethod::kLower, QuantileMethod::kHigher, QuantileMethod::kNearest,
                      QuantileMethod::kMidpoint}) {
    for (const auto& [low, high] : {std::pair{0.5, 99.5}, std::pair{1.0, 99.0}, std::pair{0.0, 100.0}, std::pair{30.0, 40.0}}) {
      for (std::size_t bound : {1u, 2u, 7u, 200u, 3001u}) {
        for (std::size_t n : {std::size_t{1}, bound / 2 + 1, bound}) {
          const bool ties = n % 2 == 0;
          std::vector<double> values, stream;
          for (std::size_t i = 0; i < n; ++i) {
            const double v = ties ? std::round(z(rng) * 3) : z(rng);
            values.push_back(v);
            stream.push_back(v);
            if (i % 5 == 0) stream.push_back(NAN);  // a gap
          }
          StreamingTails tails;
          tails.Reset(bound + bound / 5 + 1, low, high, method);  // the bound counts slots, gaps included
          tails.Add(stream.data(), stream.size() / 2);
          tails.Add(stream.data() + stream.size() / 2, stream.size() - stream.size() / 2);
          ASSERT_EQ(tails.Count(), n);
          std::vector<double> copy = values;
          const double expected = InterPercentileRange(copy, low, high, method);
          EXPECT_EQ(tails.Range(), expected) << QuantileMethodName(method) << " " << low << "-" << high << " n " << n;
          // A non-decreasing transform of the order statistics: the ranges of the square roots.
          std::vector<double> squares, roots;
          for (double v : values) squares.push_back(v * v), roots.push_back(std::abs(v));
          StreamingTails sq;
          sq.Reset(n, low, high, method);
          sq.Add(squares.data(), squares.size());
          EXPECT_EQ(sq.Range([](double x) { return std::sqrt(x); }), InterPercentileRange(roots, low, high, method));
        }
      }
    }
  }
}

// Tails given a memory resource take their buffers from it, Reset takes exactly the doubles
// ReservedValues says (what the pairwise pass sizes a tile's memory by), and the ranges are those
// of tails on the heap, through compactions and a buffer that grows past its reserve (an offer
// of many candidates near the compaction). The huge-page resource the pass uses serves both
// sizes of request.
TEST(StreamingTails, BuffersComeFromTheirMemoryResourceAsReserved) {
  class Counting : public std::pmr::memory_resource {
   public:
    std::size_t bytes = 0;

   private:
    void* do_allocate(std::size_t n, std::size_t a) override {
      bytes += n;
      return std::pmr::new_delete_resource()->allocate(n, a);
    }
    void do_deallocate(void* p, std::size_t n, std::size_t a) override { std::pmr::new_delete_resource()->deallocate(p, n, a); }
    bool do_is_equal(const std::pmr::memory_resource& o) const noexcept override { return this == &o; }
  };
  std::mt19937_64 rng(9);
  std::normal_distribution<double> z;
  std::vector<double> values(20000);
  for (double& v : values) v = z(rng);
  for (const auto& [n, low, high] : {std::tuple{std::size_t{20000}, 0.5, 99.5}, std::tuple{std::size_t{20000}, 1.0, 99.0},
                                     std::tuple{std::size_t{37}, 10.0, 90.0}}) {
    Counting counting;
    StreamingTails placed(&counting), heap;
    placed.Reset(n, low, high, QuantileMethod::kLinear);
    EXPECT_EQ(counting.bytes, StreamingTails::ReservedValues(n, low, high, QuantileMethod::kLinear) * sizeof(double));
    heap.Reset(n, low, high, QuantileMethod::kLinear);
    for (StreamingTails* t : {&placed, &heap}) {
      t->AddCount(n);  // offered in two halves, unseeded: all candidates, past the reserve
      t->Offer(values.data(), n / 2);
      t->Offer(values.data() + n / 2, n - n / 2);
    }
    if (n > 1000) {
      EXPECT_GT(counting.bytes, StreamingTails::ReservedValues(n, low, high, QuantileMethod::kLinear) * sizeof(double));
    }
    std::vector<double> first(values.begin(), values.begin() + static_cast<long>(n));
    const double expected = InterPercentileRange(first, low, high, QuantileMethod::kLinear);
    EXPECT_EQ(placed.Range(), expected);
    EXPECT_EQ(heap.Range(), expected);
  }
  internal::HugePageResource huge;
  std::pmr::monotonic_buffer_resource arena(internal::kHugePageFrom, &huge);
  StreamingTails on_arena(&arena);
  on_arena.Reset(20000, 0.5, 99.5, QuantileMethod::kLinear);
  on_arena.Add(values.data(), values.size());
  std::vector<double> copy = values;
  EXPECT_EQ(on_arena.Range(), InterPercentileRange(copy, 0.5, 99.5, QuantileMethod::kLinear));
  void* small = huge.allocate(64, 16);
  void* large = huge.allocate(internal::kHugePageFrom, 64);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(large) % internal::kHugePage, 0u);
  huge.deallocate(small, 64, 16);
  huge.deallocate(large, internal::kHugePageFrom, 64);
}

}  // namespace
}  // namespace fbm
