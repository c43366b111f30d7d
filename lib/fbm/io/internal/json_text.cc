#include "fbm/io/internal/json_text.h"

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

}  // namespace fbm::internal
