#include "fbm/synth/body.h"

#include <map>

#include <gtest/gtest.h>

#include "fbm/core/error.h"

namespace fbm::synth {
namespace {

std::map<std::string, int> MarkersPerSegment(const Body& b) {
  std::map<std::string, int> n;
  for (const auto& m : b.markers) ++n[b.segments[m.segment].name];
  return n;
}

TEST(Body, HumanIsPlugInGaitLike) {
  const Body b = BuiltinBody("human");
  EXPECT_EQ(b.segments.size(), 15u);
  EXPECT_EQ(b.markers.size(), 43u);
  auto n = MarkersPerSegment(b);
  EXPECT_EQ(n["head"], 4);
  EXPECT_EQ(n["thorax"], 5);
  EXPECT_EQ(n["pelvis"], 4);
  for (const char* s : {"Lupperarm", "Rforearm", "Lhand", "Rthigh", "Lshank", "Rfoot"}) EXPECT_GE(n[s], 2) << s;
  EXPECT_EQ(b.segments[b.head].name, "head");
  EXPECT_TRUE(b.segments[b.FindSegment("Lthigh")].sta);
  EXPECT_TRUE(b.segments[b.FindSegment("thorax")].chest);
}

TEST(Body, DenseHasSixToTenMarkersPerSegment) {
  const Body b = BuiltinBody("human-dense");
  EXPECT_GE(b.markers.size(), 120u);
  for (const auto& [s, n] : MarkersPerSegment(b)) {
    EXPECT_GE(n, 6) << s;
    EXPECT_LE(n, 10) << s;
  }
}

TEST(Body, DogAndChain) {
  const Body dog = BuiltinBody("dog");
  EXPECT_EQ(dog.segments.size(), 19u);
  for (const char* s : {"pelvis", "thorax", "neck", "head", "tail1", "tail3", "Lthigh", "Rcrus", "Lforepaw"}) {
    EXPECT_GE(dog.FindSegment(s), 0) << s;
  }
  const Body chain = BuiltinBody("chain", 4, 2);
  EXPECT_EQ(chain.segments.size(), 4u);
  EXPECT_EQ(chain.markers.size(), 8u);
  EXPECT_THROW(BuiltinBody("octopus"), Error);
}

TEST(Body, JsonRoundTrip) {
  const Body b = BuiltinBody("dog");
  const Body back = BodyFromJson(nlohmann::json::parse(BodyToJson(b).dump()), "dog.json");
  ASSERT_EQ(back.segments.size(), b.segments.size());
  ASSERT_EQ(back.markers.size(), b.markers.size());
  for (std::size_t s = 0; s < b.segments.size(); ++s) {
    EXPECT_EQ(back.segments[s].parent, b.segments[s].parent);
    EXPECT_EQ(back.segments[s].joint.type, b.segments[s].joint.type);
    EXPECT_EQ(back.segments[s].joint_in_parent_mm, b.segments[s].joint_in_parent_mm);
  }
  EXPECT_EQ(back.head, b.head);
}

TEST(Body, InvalidJsonIsRefused) {
  nlohmann::json j = BodyToJson(BuiltinBody("chain", 2, 1));
  j["segments"][1]["parent"] = "nowhere";
  EXPECT_THROW(BodyFromJson(j, "b.json"), Error);
  j = BodyToJson(BuiltinBody("chain", 2, 1));
  j["segments"][1]["joint"]["limits_deg"][0] = {10, 20};  // excludes the rest pose
  EXPECT_THROW(BodyFromJson(j, "b.json"), Error);
  j = BodyToJson(BuiltinBody("chain", 2, 1));
  j["markers"][0]["segment"] = "S9";
  EXPECT_THROW(BodyFromJson(j, "b.json"), Error);
}

TEST(Body, PerturbationIsSeededAndBounded) {
  const Body b = BuiltinBody("human");
  const Body p1 = PerturbBody(b, {}, 3), p2 = PerturbBody(b, {}, 3), p3 = PerturbBody(b, {}, 4);
  EXPECT_EQ(p1.markers[10].offset_in_segment_mm, p2.markers[10].offset_in_segment_mm);
  EXPECT_NE(p1.markers[10].offset_in_segment_mm, p3.markers[10].offset_in_segment_mm);
  for (std::size_t s = 1; s < b.segments.size(); ++s) {
    const double ratio = p1.segments[s].joint_in_parent_mm.norm() / b.segments[s].joint_in_parent_mm.norm();
    EXPECT_NEAR(ratio, 1.0, 0.06 + 1e-12);
  }
}

}  // namespace
}  // namespace fbm::synth
