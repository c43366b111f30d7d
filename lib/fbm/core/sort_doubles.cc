#include "fbm/core/internal/sort_doubles.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "fbm/core/internal/parallel.h"

namespace fbm::internal {
namespace {

constexpr int kDigitBits = 11;
constexpr int kDigits = (64 + kDigitBits - 1) / kDigitBits;  // 6
constexpr std::size_t kBuckets = std::size_t{1} << kDigitBits;
constexpr std::uint64_t kSign = std::uint64_t{1} << 63;

// Unsigned keys in the doubles' order: a non-negative double's bits with the sign bit set, a
// negative one's bits all flipped (larger magnitudes are then smaller keys).
std::uint64_t ToKey(double v) {
  const auto u = std::bit_cast<std::uint64_t>(v);
  return u ^ ((u & kSign) != 0 ? ~std::uint64_t{0} : kSign);
}

double FromKey(std::uint64_t k) { return std::bit_cast<double>(k ^ ((k & kSign) != 0 ? kSign : ~std::uint64_t{0})); }

std::size_t Digit(std::uint64_t key, int d) { return static_cast<std::size_t>(key >> (kDigitBits * d)) & (kBuckets - 1); }

}  // namespace

void SortDoubles(std::span<double> values) {
  const std::size_t n = values.size();
  if (n < kRadixSortFrom) {
    std::sort(values.begin(), values.end());
    return;
  }
  // The keys move between one buffer and the values' own storage (as bits, through memcpy);
  // the buffer is not zeroed first (fresh pages are most of a sort's cost on a virtual machine).
  std::vector<std::uint64_t, DefaultInitAllocator<std::uint64_t>> buffer(n);
  double* const v = values.data();
  auto load = [v](std::size_t i) {
    std::uint64_t k;
    std::memcpy(&k, v + i, sizeof k);
    return k;
  };
  auto store = [v](std::size_t i, std::uint64_t k) { std::memcpy(v + i, &k, sizeof k); };
  // Every digit's histogram in one pass.
  std::array<std::array<std::size_t, kBuckets>, kDigits> counts{};
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t k = ToKey(v[i]);
    buffer[i] = k;
    for (int d = 0; d < kDigits; ++d) ++counts[static_cast<std::size_t>(d)][Digit(k, d)];
  }
  bool in_buffer = true;
  for (int d = 0; d < kDigits; ++d) {
    std::array<std::size_t, kBuckets>& c = counts[static_cast<std::size_t>(d)];
    // A digit all keys share leaves their order as it is (buffer[0] holds one of the keys).
    if (c[Digit(buffer[0], d)] == n) continue;
    std::size_t start = 0;
    for (std::size_t& b : c) start += std::exchange(b, start);
    if (in_buffer) {
      for (std::size_t i = 0; i < n; ++i) store(c[Digit(buffer[i], d)]++, buffer[i]);
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t k = load(i);
        buffer[c[Digit(k, d)]++] = k;
      }
    }
    in_buffer = !in_buffer;
  }
  for (std::size_t i = 0; i < n; ++i) v[i] = FromKey(in_buffer ? buffer[i] : load(i));
}

}  // namespace fbm::internal
