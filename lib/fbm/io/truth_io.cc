#include "fbm/io/truth_io.h"

#include "fbm/core/error.h"
#include "fbm/io/file.h"
#include "fbm/io/internal/json_text.h"
#include "fbm/io/internal/text.h"

namespace fbm {

ReferenceStructure ReferenceFromTruthJson(const nlohmann::json& j, const std::string& name) {
  try {
    if (j.value("schema", "") != "fbm-truth") throw Error(name + ": not an fbm truth file (no \"schema\": \"fbm-truth\")");
    if (internal::JsonIntOr(j, "schema_version", 0) != 1) throw Error(name + ": unsupported fbm truth schema version");
    ReferenceStructure r;
    for (const auto& s : j.at("segments")) r.segment_names.push_back(s.at("name").get<std::string>());
    auto index = [&](const nlohmann::json& v) -> int {
      if (v.is_null()) return -1;
      const std::string n = v.get<std::string>();
      for (std::size_t i = 0; i < r.segment_names.size(); ++i) {
        if (r.segment_names[i] == n) return static_cast<int>(i);
      }
      throw Error(name + ": unknown segment '" + n + "'");
    };
    for (const auto& s : j.at("segments")) r.segment_parent.push_back(index(s.at("fbm_parent")));
    r.root_segment = index(j.at("fbm_root"));
    for (const auto& m : j.at("markers")) {
      r.marker_labels.push_back(m.at("label").get<std::string>());
      r.marker_segment.push_back(index(m.at("segment")));
    }
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw Error(name + ": malformed truth file: " + e.what());
  }
}

ReferenceStructure ParseTruthJson(std::string_view text, const std::string& name) {
  return ReferenceFromTruthJson(internal::ParseJsonText(text, name), name);
}

ReferenceStructure ReadTruthStructure(const std::string& path) {
  const MappedFile file(path);
  return ParseTruthJson(file.text(), path);
}

}  // namespace fbm
