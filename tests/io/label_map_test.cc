#include "fbm/io/label_map.h"

#include <gtest/gtest.h>

#include "fbm/core/error.h"

namespace fbm {
namespace {

const nlohmann::json kMap = nlohmann::json::parse(R"({
  "schema": "fbm-label-map", "schema_version": 1, "name": "t", "source": "test",
  "segments": [{"name": "head", "parent": null}, {"name": "arm", "parent": "head"}, {"name": "Hand", "parent": "arm"}],
  "rules": [{"match": "^[LR]FHD$", "segment": "head"}, {"match": "^L(ELB|UPA)$", "segment": "arm"},
            {"match": "^Sk_(Hand)[0-9]+$", "segment": "$1"}]})");

TEST(LabelMap, MapsLabelsBySegmentRules) {
  const ReferenceStructure r = ReferenceFromLabelMap(kMap, {"LFHD", "S1:LELB", "LUPA", "HEDO", "Sk_Hand2"}, "m.json");
  EXPECT_EQ(r.marker_segment, (std::vector<int>{0, 1, 1, -1, 2}));  // the subject prefix is ignored
  EXPECT_EQ(r.segment_parent, (std::vector<int>{-1, 0, 1}));
  EXPECT_EQ(r.root_segment, 0);
}

TEST(LabelMap, RefusesMalformedMaps) {
  nlohmann::json m = kMap;
  m["segments"][1]["parent"] = "leg";
  EXPECT_THROW(ReferenceFromLabelMap(m, {}, "m.json"), Error);
  m = kMap;
  m["segments"][1]["parent"] = nullptr;
  EXPECT_THROW(ReferenceFromLabelMap(m, {}, "m.json"), Error);  // two roots
  m = kMap;
  m["rules"][0]["match"] = "([";
  EXPECT_THROW(ReferenceFromLabelMap(m, {}, "m.json"), Error);
  m = kMap;
  m["schema"] = "fbm-model";
  EXPECT_FALSE(IsLabelMap(m));
  EXPECT_THROW(ReferenceFromLabelMap(m, {}, "m.json"), Error);
}


// A repeated repetition takes exponential time in std::regex's backtracking (a fuzzing finding:
// "[LR]****...PSI" hung fbm score); such rules are refused, the usual ones still pass.
TEST(LabelMap, RefusesPatternsThatRepeatARepetition) {
  auto with_rule = [](const char* pattern) {
    nlohmann::json m = kMap;
    m["rules"][0]["match"] = pattern;
    return m;
  };
  // Each pattern refused with a message that holds `why`.
  auto expect_refused = [&](std::initializer_list<const char*> patterns, const std::string& why) {
    for (const char* bad : patterns) {
      try {
        ReferenceFromLabelMap(with_rule(bad), {"LFHD"}, "m.json");
        ADD_FAILURE() << bad << " was accepted";
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
      }
    }
  };
  auto expect_accepted = [&](std::initializer_list<const char*> patterns) {
    for (const char* good : patterns) EXPECT_NO_THROW(ReferenceFromLabelMap(with_rule(good), {"LFHD"}, "m.json")) << good;
  };
  expect_refused({"^[LR]**PSI$", "^(a+)*$", "^(ab*)+$", "^a+{2}$", "^((a)*)+$", "^a*??$", "^(?:x+)+$"}, "repeats a repetition");
  expect_accepted({"^[LR](FHD|BHD)$", "^LTH[0-9]+$", "^(C7|T10|[LR]SHO)$", "^a*?b$", "^[*+?]x$", "^\\*+$",
                   "^Skeleton_(Head|Chest)[0-9]+$", "^(a)(b)*$", "^a{2,3}b+$"});
  // Numbers std::regex would read without a bound (fuzzing: a backreference "\\666...6" overflowed
  // a long in its compiler) are refused before it sees them; small counts stay.
  expect_refused({"^L(U\\66666666666666666666666)$", "^(a)\\1$", "^a{99999999999999999999}$", "^a{2,1001}$", "^a{00001001}$"},
                 "which label maps do not support");
  expect_accepted({"^a{1000}$", "^a{2,1000}$", "^[{9999}]x$", "^LTH12345$", "^\\{99999\\}$"});
  // A label far longer than any marker name matches no rule (and costs no deep recursion).
  const ReferenceStructure r = ReferenceFromLabelMap(kMap, {"L" + std::string(100000, 'E') + "LB"}, "m.json");
  EXPECT_EQ(r.marker_segment, (std::vector<int>{-1}));
}

}  // namespace
}  // namespace fbm
