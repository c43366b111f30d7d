#include "fbm/io/label_map.h"

#include <cctype>
#include <regex>
#include <vector>

#include "fbm/core/error.h"

namespace fbm {
namespace {

// Whether a pattern repeats a repetition: a quantifier right after a quantifier ("a**", "a+{2}";
// a lazy "?" after a quantifier is allowed once) or applied to a group that holds one
// ("(a+)*"). std::regex matches by backtracking, and such patterns take time exponential in
// the label's length (found by fuzzing: a label map with "[LR]****...PSI" hung `fbm score`).
// Marker-name conventions need neither.
bool RepeatsARepetition(const std::string& p) {
  std::vector<bool> group_has_quantifier;  // per open group
  enum class Last { kAtom, kQuantifier, kLazy, kGroupWithQuantifier, kNone } last = Last::kNone;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const char c = p[i];
    const bool quantifier = c == '*' || c == '+' || c == '?' || c == '{';
    if (quantifier) {
      if (c == '?' && last == Last::kQuantifier) {
        last = Last::kLazy;
        continue;
      }
      if (last == Last::kQuantifier || last == Last::kLazy || last == Last::kGroupWithQuantifier) return true;
      if (c == '{') {
        const std::size_t close = p.find('}', i);
        if (close != std::string::npos) i = close;
      }
      if (!group_has_quantifier.empty()) group_has_quantifier.back() = true;
      last = Last::kQuantifier;
      continue;
    }
    switch (c) {
      case '\\':
        ++i;  // the escaped character is an atom
        last = Last::kAtom;
        break;
      case '[':  // a class is one atom: skip to its closing bracket
        for (++i; i < p.size() && p[i] != ']'; ++i) {
          if (p[i] == '\\') ++i;
        }
        last = Last::kAtom;
        break;
      case '(':
        group_has_quantifier.push_back(false);
        if (i + 1 < p.size() && p[i + 1] == '?') ++i;  // (?: (?= (?! : not a quantifier
        last = Last::kNone;
        break;
      case ')': {
        const bool had = !group_has_quantifier.empty() && group_has_quantifier.back();
        if (!group_has_quantifier.empty()) group_has_quantifier.pop_back();
        if (had && !group_has_quantifier.empty()) group_has_quantifier.back() = true;
        last = had ? Last::kGroupWithQuantifier : Last::kAtom;
        break;
      }
      case '|':
        last = Last::kNone;
        break;
      default:
        last = Last::kAtom;
    }
  }
  return false;
}

// Why a pattern's numbers cannot be compiled safely, or empty: a backreference ("\\1"; std::regex
// reads its number into a long without a bound, and fuzzing found "\\666...6" overflowing it) or
// a repetition count above 1 000 ("a{99999999999}", read the same way). Marker-name conventions
// need neither.
std::string UnsafeNumber(const std::string& p) {
  bool in_class = false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const char c = p[i];
    if (c == '\\') {
      if (i + 1 < p.size() && p[i + 1] >= '1' && p[i + 1] <= '9') return "a backreference";
      ++i;
      continue;
    }
    if (in_class) {
      in_class = c != ']';
      continue;
    }
    if (c == '[') {
      in_class = true;
      continue;
    }
    if (c != '{') continue;
    for (std::size_t k = i + 1, digits = 0; k < p.size() && p[k] != '}'; ++k) {
      digits = std::isdigit(static_cast<unsigned char>(p[k])) ? digits + 1 : 0;
      if (digits > 3 && !(digits == 4 && p.compare(k - 3, 4, "1000") == 0)) return "a repetition count above 1000";
    }
  }
  return "";
}

// Labels longer than this match no rule (std::regex recurses once per character it repeats
// over; marker names are a few characters).
constexpr std::size_t kMaxMatchedLabel = 256;

}  // namespace

bool IsLabelMap(const nlohmann::json& j) {
  if (!j.is_object()) return false;
  const auto it = j.find("schema");  // any JSON value: only the string "fbm-label-map" says yes
  return it != j.end() && it->is_string() && it->get_ref<const std::string&>() == "fbm-label-map";
}

ReferenceStructure ReferenceFromLabelMap(const nlohmann::json& j, const std::vector<std::string>& labels,
                                         const std::string& name) {
  if (!IsLabelMap(j)) throw Error(name + ": not an fbm label map (no \"schema\": \"fbm-label-map\")");
  try {
    ReferenceStructure r;
    for (const auto& s : j.at("segments")) r.segment_names.push_back(s.at("name").get<std::string>());
    auto segment = [&](const std::string& s) {
      for (std::size_t k = 0; k < r.segment_names.size(); ++k) {
        if (r.segment_names[k] == s) return static_cast<int>(k);
      }
      throw Error(name + ": label map names an unknown segment '" + s + "'");
    };
    r.root_segment = -1;
    for (const auto& s : j.at("segments")) {
      const int parent = s.at("parent").is_null() ? -1 : segment(s.at("parent").get<std::string>());
      r.segment_parent.push_back(parent);
      if (parent < 0) {
        if (r.root_segment >= 0) throw Error(name + ": label map has two root segments");
        r.root_segment = static_cast<int>(r.segment_parent.size()) - 1;
      }
    }
    if (r.root_segment < 0) throw Error(name + ": label map has no root segment");
    for (std::size_t s = 0; s < r.segment_parent.size(); ++s) {
      int steps = 0;
      for (int a = static_cast<int>(s); a >= 0; a = r.segment_parent[a]) {
        if (++steps > static_cast<int>(r.segment_parent.size())) throw Error(name + ": label map segments form a cycle");
      }
    }
    // A rule's segment is a name, or "$1": the segment named by the first capture group.
    std::vector<std::pair<std::regex, int>> rules;
    for (const auto& rule : j.at("rules")) {
      const std::string pattern = rule.at("match"), target = rule.at("segment");
      // std::regex compiles and matches by recursion: a bounded pattern keeps the stack bounded.
      constexpr std::size_t kMaxPattern = 256;
      if (pattern.size() > kMaxPattern) {
        throw Error(name + ": label map rule's pattern is longer than " + std::to_string(kMaxPattern) + " characters");
      }
      if (const std::string why = UnsafeNumber(pattern); !why.empty()) {
        throw Error(name + ": label map rule '" + pattern.substr(0, 40) + (pattern.size() > 40 ? "...'" : "'") + " has " + why +
                    ", which label maps do not support");
      }
      if (RepeatsARepetition(pattern)) {
        throw Error(name + ": label map rule '" + pattern +
                    "' repeats a repetition (as in a** or (a+)*), which can take exponential time to match");
      }
      try {
        rules.emplace_back(std::regex(pattern, std::regex::ECMAScript), target == "$1" ? -2 : segment(target));
      } catch (const std::regex_error&) {
        throw Error(name + ": label map rule has a bad regular expression '" + pattern + "'");
      }
    }
    for (const std::string& label : labels) {
      const std::size_t colon = label.rfind(':');
      const std::string bare = colon == std::string::npos ? label : label.substr(colon + 1);
      int seg = -1;
      for (const auto& [re, s] : rules) {
        if (bare.size() > kMaxMatchedLabel) break;
        std::smatch match;
        if (std::regex_match(bare, match, re)) {
          seg = s == -2 ? (match.size() > 1 ? segment(match[1].str()) : -1) : s;
          break;
        }
      }
      r.marker_labels.push_back(label);
      r.marker_segment.push_back(seg);
    }
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw Error(name + ": malformed label map: " + e.what());
  }
}

}  // namespace fbm
