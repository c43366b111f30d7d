#include "fbm/io/model_io.h"

#include <cmath>

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "fbm/io/internal/text.h"

namespace fbm {
namespace {

FbmModel HandModel() {
  FbmModel m;
  m.fbm_version = "test";
  m.source = {"a.c3d", "c3d", 100, 3, 50.0, nlohmann::json::object(), {}};
  m.markers = {"A", "B", "C"};
  m.tdcb = {{0, 0.0, 1.0, 0}, {1, 5.0, 2.0, 3}, {2, 9.0, 0.5, 9}};
  m.peak_marker = 0;
  m.up_axis = "z";
  m.groups = {{0, {0, 1}, 0, -1, {}}, {1, {2}, 2, 0, {{0, 1}}}};
  m.root_group = 0;
  m.distance_threshold = {"distance", 7.5, 1.0, 4.0, 7.5, {{0.5, 4, 1}, {0.5, 11, 1}}, "bic", "log", {10, 5}, 3, ""};
  m.coherence_threshold = {"coherence", NAN, 1.0, NAN, NAN, {}, "bic", "identity", {}, 0, "no values"};
  m.unknown_pairs = {{1, 2}};
  m.computed = {1};
  m.options = {{"s_distance", 1.0}};
  return m;
}

TEST(ModelIo, JsonRoundTrip) {
  const FbmModel m = HandModel();
  const nlohmann::json j = ModelToJson(m);
  EXPECT_EQ(j["schema_version"], kFbmModelSchemaVersion);
  EXPECT_EQ(j["groups"][1]["parent"], 0);
  EXPECT_TRUE(j["groups"][0]["parent"].is_null());
  EXPECT_EQ(j["groups"][0]["markers"][1], "B");
  EXPECT_TRUE(j["thresholds"]["coherence"]["value"].is_null());  // NaN as null
  const FbmModel back = ModelFromJson(nlohmann::json::parse(j.dump()), "m.json");
  EXPECT_EQ(back.markers, m.markers);
  EXPECT_EQ(back.groups[1].votes.at(0), 1);
  EXPECT_EQ(back.groups[1].parent, 0);
  EXPECT_EQ(back.groups[0].parent, -1);
  EXPECT_EQ(back.tdcb[1].d_td, 5.0);
  EXPECT_EQ(back.distance_threshold.components[1].mean, 11);
  EXPECT_EQ(back.distance_threshold.transform, "log");
  EXPECT_TRUE(std::isnan(back.coherence_threshold.value));
  EXPECT_EQ(back.unknown_pairs, m.unknown_pairs);
  EXPECT_EQ(j["computed"][0], "B");
  EXPECT_EQ(back.computed, m.computed);
  EXPECT_EQ(back.GroupOf(2), 1);
}

TEST(ModelIo, RefusesOtherSchemas) {
  nlohmann::json j = ModelToJson(HandModel());
  j["schema_version"] = 99;
  EXPECT_THROW(ModelFromJson(j, "m.json"), Error);
  EXPECT_THROW(ModelFromJson(nlohmann::json{{"a", 1}}, "m.json"), Error);
  j = ModelToJson(HandModel());
  j["groups"][0]["markers"][0] = "NOPE";
  EXPECT_THROW(ModelFromJson(j, "m.json"), Error);
}

TEST(ModelIo, DotHasOneNodePerGroupAndVotedEdges) {
  const std::string dot = ModelToDot(HandModel());
  EXPECT_NE(dot.find("g0 [label=\"G0 (root)\\nA, B\"]"), std::string::npos) << dot;
  EXPECT_NE(dot.find("g0 -> g1 [label=\"1/1\"]"), std::string::npos) << dot;
}

TEST(ModelIo, MatrixCsvLeavesUnknownEmpty) {
  Eigen::MatrixXd x(2, 2);
  x << 0, NAN, NAN, 0;
  const std::string csv = EncodeLabelledMatrixCsv({"A", "B"}, x);
  EXPECT_EQ(csv, ",A,B\nA,0,\nB,,0\n");
}

}  // namespace
}  // namespace fbm

namespace fbm {
namespace {

std::string ErrorOfModel(const nlohmann::json& j) {
  try {
    ModelFromJson(j, "m.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ModelIo, RefusesGroupsThatAreNotOneTree) {
  // Hand-edited models reach `fbm joints` and `fbm score`: a bad tree is a clear error.
  nlohmann::json j = ModelToJson(HandModel());
  j["groups"][1]["id"] = 5;
  EXPECT_EQ(ErrorOfModel(j), "m.json: malformed fbm model: group 1 has id 5");
  j = ModelToJson(HandModel());
  j["groups"][1]["parent"] = 7;
  EXPECT_EQ(ErrorOfModel(j), "m.json: malformed fbm model: group 1 has parent 7");
  j = ModelToJson(HandModel());
  j["groups"][1]["parent"] = nullptr;
  EXPECT_EQ(ErrorOfModel(j), "m.json: malformed fbm model: group 1 has no parent but is not the root");
  j = ModelToJson(HandModel());
  j["groups"][0]["parent"] = 1;  // 0 -> 1 -> 0
  EXPECT_EQ(ErrorOfModel(j), "m.json: malformed fbm model: group 0 is the root but has a parent");
  j["root_group"] = 5;
  EXPECT_NE(ErrorOfModel(j), "");
}

TEST(ModelIo, RefusesAMarkerInTwoGroupsAndAForeignInitialMarker) {
  nlohmann::json j = ModelToJson(HandModel());
  j["groups"][1]["markers"].push_back("A");
  EXPECT_EQ(ErrorOfModel(j), "m.json: malformed fbm model: marker 'A' is in groups 0 and 1");
  j = ModelToJson(HandModel());
  j["groups"][1]["initial"] = "B";
  EXPECT_EQ(ErrorOfModel(j), "m.json: malformed fbm model: the initial marker of group 1 is not one of its markers");
  j = ModelToJson(HandModel());
  j["groups"][1]["markers"] = nlohmann::json::array();  // an empty group
  EXPECT_EQ(ErrorOfModel(j), "m.json: malformed fbm model: the initial marker of group 1 is not one of its markers");
}

// Integers of a model are checked before they are converted: nlohmann's get<int>() casts a float
// such as 1.33e73 to int, undefined behaviour (fuzz_model_json, 2026-12-18: a group id; the input
// is tests/data/fuzz/model_json/group-id-float-beyond-int-ubsan.json). 3.0 is still 3.
TEST(ModelIo, RefusesIntegersThatAreNotInts) {
  const std::string malformed = "m.json: malformed fbm model: [json.exception.type_error.302] ";
  for (const char* field : {"id", "parent"}) {
    for (const nlohmann::json& bad : {nlohmann::json(1.33e73), nlohmann::json(-1e10), nlohmann::json(0.5),
                                      nlohmann::json(std::uint64_t{1} << 40), nlohmann::json("1")}) {
      nlohmann::json j = ModelToJson(HandModel());
      j["groups"][1][field] = bad;
      EXPECT_EQ(ErrorOfModel(j).rfind(malformed, 0), 0u) << field << " " << bad.dump() << ": " << ErrorOfModel(j);
    }
  }
  nlohmann::json j = ModelToJson(HandModel());
  j["groups"][1]["votes"]["0"] = 1e300;
  EXPECT_EQ(ErrorOfModel(j).rfind(malformed, 0), 0u) << ErrorOfModel(j);
  j = ModelToJson(HandModel());
  j["root_group"] = -3e9;
  EXPECT_EQ(ErrorOfModel(j).rfind(malformed, 0), 0u) << ErrorOfModel(j);
  j = ModelToJson(HandModel());
  j["source"]["frames"] = 1e20;
  EXPECT_EQ(ErrorOfModel(j).rfind(malformed, 0), 0u) << ErrorOfModel(j);
  j = ModelToJson(HandModel());
  j["tdcb"]["order"][0]["bucket"] = 2.5;
  EXPECT_EQ(ErrorOfModel(j).rfind(malformed, 0), 0u) << ErrorOfModel(j);
  j = ModelToJson(HandModel());
  j["thresholds"]["distance"]["num_values"] = 1e40;
  EXPECT_EQ(ErrorOfModel(j).rfind(malformed, 0), 0u) << ErrorOfModel(j);
  // Integral floats are integers.
  j = ModelToJson(HandModel());
  j["groups"][1]["parent"] = 0.0;
  j["root_group"] = 0.0;
  j["schema_version"] = 1.0;
  EXPECT_EQ(ErrorOfModel(j), "");
}

}  // namespace
}  // namespace fbm
