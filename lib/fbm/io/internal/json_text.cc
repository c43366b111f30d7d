#include "fbm/io/internal/json_text.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include "fbm/core/error.h"

namespace fbm::internal {
namespace {

// The deepest nesting of arrays and objects outside strings (a cheap scan, no parse).
int NestingDepth(std::string_view text) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

}  // namespace

nlohmann::json ParseJsonText(std::string_view text, const std::string& name) {
  if (NestingDepth(text) > kMaxJsonDepth) {
    throw Error(name + ": not valid JSON for fbm: nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(name + ": not valid JSON: " + e.what());
  }
}

int JsonInt(const nlohmann::json& v, const std::string& what) {
  constexpr int kMin = std::numeric_limits<int>::min(), kMax = std::numeric_limits<int>::max();
  if (v.is_number_unsigned()) {
    if (v.get<std::uint64_t>() <= static_cast<std::uint64_t>(kMax)) return static_cast<int>(v.get<std::uint64_t>());
  } else if (v.is_number_integer()) {
    const std::int64_t i = v.get<std::int64_t>();
    if (i >= kMin && i <= kMax) return static_cast<int>(i);
  } else if (v.is_number_float()) {
    const double x = v.get<double>();
    if (x >= kMin && x <= kMax && std::floor(x) == x) return static_cast<int>(x);
  }
  throw nlohmann::json::type_error::create(302, what + " must be an integer of at most 10 digits, not " + v.dump(), &v);
}

int JsonIntOr(const nlohmann::json& object, const std::string& key, int fallback) {
  if (!object.is_object()) return object.value(key, fallback);  // nlohmann's type_error for a non-object
  const auto it = object.find(key);
  return it == object.end() ? fallback : JsonInt(*it, "\"" + key + "\"");
}

}  // namespace fbm::internal
