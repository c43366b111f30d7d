#pragma once
// What every fbm fuzz target shares: a user's bytes may only end in a result or in fbm::Error.
// Any other exception escapes LLVMFuzzerTestOneInput and libFuzzer reports it as a crash, as it
// does an abort (FBM_CHECK), a sanitizer finding, a hang (-timeout) or memory beyond -rss_limit_mb.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "fbm/core/error.h"

namespace fbm::fuzz {

inline std::span<const std::uint8_t> Bytes(const std::uint8_t* data, std::size_t size) { return {data, size}; }
inline std::string_view Text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `f`; fbm::Error (bad input, reported to the user as one line and exit 2) is an answer.
template <typename F>
int Run(F&& f) {
  try {
    f();
  } catch (const fbm::Error&) {
  }
  return 0;
}

}  // namespace fbm::fuzz
