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

}  // namespace
}  // namespace fbm
