#pragma once
// Reading the structure part of a `truth.json` (schema "fbm-truth", written by `fbm synth`):
// markers with their segments and the segment tree rooted as FBM roots it.

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "fbm/core/reference_structure.h"

namespace fbm {

ReferenceStructure ReferenceFromTruthJson(const nlohmann::json& json, const std::string& name);
// The text of a truth.json; fbm::Error naming `name` for anything else.
ReferenceStructure ParseTruthJson(std::string_view text, const std::string& name);
ReferenceStructure ReadTruthStructure(const std::string& path);

}  // namespace fbm
