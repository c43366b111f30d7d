#pragma once
// Parsing JSON text from a user's file.

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace fbm::internal {

// The JSON value of `text`, or fbm::Error("NAME: not valid JSON ...") with nlohmann's position.
// Nesting deeper than kMaxJsonDepth is refused before parsing: fbm's files nest a few levels, and
// parts of a model.json are kept as JSON and written out again, which recurses once per level
// (a file of a million '[' would exhaust the stack there).
nlohmann::json ParseJsonText(std::string_view text, const std::string& name);

inline constexpr int kMaxJsonDepth = 256;

}  // namespace fbm::internal
