#pragma once
// The finaliser of SplitMix64 (Steele, Lea & Flood 2014): a bijection of 64-bit words that spreads
// every input bit over the output, for deriving independent seeds from small counters.
#include <cstdint>

namespace fbm::internal {

inline std::uint64_t MixSeed(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace fbm::internal
