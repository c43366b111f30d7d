// `--method paper` stays exactly the seed's method: its outputs on two generated captures must
// equal those the build before `--method auto` wrote (tests/structure/fixtures).
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fbm/structure/pipeline.h"
#include "fbm/synth/synthesize.h"

namespace fbm {
namespace {

TEST(PaperMethod, OutputsAreThoseOfTheBuildBeforeAuto) {
#if defined(__clang__) || !defined(__GNUC__)
  // The fixture holds the GCC build's outputs. Another compiler rounds the generator's geometry
  // differently (the clang build's synthetic captures differ from GCC's in the last bits), and the
  // paper's knife-edge decisions follow; R^E and R^c of one file are the same in both builds.
  GTEST_SKIP() << "fixture written by the GCC build; this build's compiler generates other captures";
#endif
  constexpr double kThresholdTolerance = 1e-9;  // the same arithmetic: equal up to printing
  std::ifstream in(std::string(FBM_TEST_SOURCE_DIR) + "/tests/structure/fixtures/paper_method_outputs.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json fixture = nlohmann::json::parse(in);
  for (const auto& [name, c] : fixture.at("captures").items()) {
    const nlohmann::json& o = c.at("synth");
    synth::SynthOptions so;
    so.body = o.at("body");
    so.motion.type = o.at("motion") == "gait" ? synth::MotionType::kGait : synth::MotionType::kRom;
    so.motion.seconds = o.at("seconds");
    so.artefacts.noise_mm = o.at("noise_mm");
    so.artefacts.breathing_mm = o.value("breathing_mm", 0.0);
    so.artefacts.sta_mm_per_rad = o.value("sta_mm_per_rad", 0.0);
    so.artefacts.sta_wobble_mm = o.value("sta_wobble_mm", 0.0);
    so.artefacts.occluded_fraction = o.at("occluded_fraction");
    so.seed = o.at("seed");
    so.motion.floor_contact = o.value("floor_contact", false);  // the generator of f2d2673 had none
    const synth::SynthResult s = synth::Synthesize(so);
    FbmOptions options;
    options.vertical = VerticalRule::kGiven;  // f2d2673's vertical: +z as given
    const FbmModel m = InferFbm(options, s.capture).model;
    EXPECT_EQ(m.method, "paper");
    ASSERT_EQ(m.groups.size(), c.at("groups").size()) << name;
    for (std::size_t g = 0; g < m.groups.size(); ++g) {
      std::vector<std::string> labels;
      for (int k : m.groups[g].markers) labels.push_back(m.markers[k]);
      EXPECT_EQ(labels, c.at("groups")[g].get<std::vector<std::string>>()) << name << " group " << g;
      EXPECT_EQ(m.groups[g].parent, c.at("parents")[g].get<int>()) << name << " group " << g;
    }
    EXPECT_EQ(m.root_group, c.at("root_group").get<int>());
    EXPECT_NEAR(m.distance_threshold.value, c.at("distance_threshold").get<double>(), kThresholdTolerance) << name;
    EXPECT_NEAR(m.coherence_threshold.value, c.at("coherence_threshold").get<double>(), kThresholdTolerance) << name;
  }
}

}  // namespace
}  // namespace fbm
