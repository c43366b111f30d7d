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

// An integer field of a user's JSON: a JSON integer, or a number with an integral value, within
// int's range. nlohmann's own get<int>() casts a float such as 1e73 to int, which is undefined
// behaviour (fuzz_model_json found it); anything else throws nlohmann's type_error 302 naming
// `what`, which the readers turn into their one-line "malformed" error.
int JsonInt(const nlohmann::json& value, const std::string& what);
// The same for an optional field of an object: `fallback` when it has no `key`.
int JsonIntOr(const nlohmann::json& object, const std::string& key, int fallback);

}  // namespace fbm::internal
