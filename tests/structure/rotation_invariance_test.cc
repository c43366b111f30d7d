// One capture, one FBM. The same capture in any orientation and position gives the same groups,
// the same tree and the same root, for every inference method, with the default vertical rule
// (the floor under the motion). Bodies: a human doing a ROM, a dog walking, a human lying on the
// back and a dog lying on its side, all on a floor (synth/motion.h), with noise and soft tissue.
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "fbm/io/capture_io.h"
#include "fbm/io/model_io.h"
#include "fbm/structure/pipeline.h"
#include "fbm/synth/synthesize.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

struct Subject {
  std::string body;
  synth::MotionType motion;
  synth::Posture posture;
};

Capture Generate(const Subject& s, std::uint64_t seed) {
  synth::SynthOptions o;
  o.body = s.body;
  o.motion.type = s.motion;
  o.motion.posture = s.posture;
  o.motion.seconds = 20;
  o.artefacts.noise_mm = 0.5;
  o.artefacts.sta_mm_per_rad = 5;
  o.seed = seed;
  return synth::Synthesize(o).capture;
}

void ExpectSameModel(const FbmModel& a, const FbmModel& b, const std::string& what) {
  ASSERT_EQ(a.groups.size(), b.groups.size()) << what;
  for (std::size_t g = 0; g < a.groups.size(); ++g) {
    EXPECT_EQ(a.groups[g].markers, b.groups[g].markers) << what << ", group " << g;
    EXPECT_EQ(a.groups[g].parent, b.groups[g].parent) << what << ", group " << g;
  }
  EXPECT_EQ(a.root_group, b.root_group) << what;
  EXPECT_EQ(a.unassigned, b.unassigned) << what;
}

TEST(RotationInvariance, SameGroupsAndTreeInAnyOrientation) {
  constexpr int kRotations = 3;
  const std::vector<Subject> subjects = {{"human", synth::MotionType::kRom, synth::Posture::kUpright},
                                         {"dog", synth::MotionType::kGait, synth::Posture::kUpright},
                                         {"human", synth::MotionType::kRom, synth::Posture::kSupine},
                                         {"dog", synth::MotionType::kRom, synth::Posture::kSide}};
  std::mt19937_64 rng(2026);
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> shift(-3000, 3000);
  for (const Subject& s : subjects) {
    const Capture upright = Generate(s, 7);
    for (const FbmMethod method : {FbmMethod::kPaper, FbmMethod::kAuto}) {
      FbmOptions o;
      o.method = method;
      const FbmModel reference = InferFbm(o, upright).model;
      for (int k = 0; k < kRotations; ++k) {
        const Eigen::Matrix3d R = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
        Capture moved = upright;
        moved.points = upright.points.RigidlyMoved(R, Eigen::Vector3d(shift(rng), shift(rng), shift(rng)));
        const FbmResult r = InferFbm(o, moved);
        const std::string what = s.body + " " + std::string(synth::PostureName(s.posture)) + " " +
                                 (method == FbmMethod::kPaper ? "paper" : "auto") + ", rotation " + std::to_string(k);
        EXPECT_TRUE(r.model.vertical.at("estimate").at("confident").get<bool>()) << what;
        ExpectSameModel(reference, r.model, what);
      }
    }
  }
}

// The same capture stored as C3D (z-up by convention), TRC (y-up by convention) and TSV gives the
// same model.json apart from `source` (which names the file and what its format implies), for
// every method: the text formats keep every float, and the vertical comes from the motion.
TEST(FormatInvariance, SameModelFromC3dTrcAndTsv) {
  const Capture generated = Generate({"dog", synth::MotionType::kGait, synth::Posture::kUpright}, 3);
  const std::string stem = testing::TempPath("format_invariance");
  for (const FbmMethod method : {FbmMethod::kPaper, FbmMethod::kAuto}) {
    FbmOptions o;
    o.method = method;
    nlohmann::json reference;
    for (const std::string ext : {"c3d", "trc", "tsv"}) {
      WriteCapture(generated, stem + "." + ext);
      const Capture read = ReadCapture(stem + "." + ext);
      ASSERT_EQ(read.source.format, ext);
      nlohmann::json j = ModelToJson(InferFbm(o, read).model);
      j.erase("source");
      if (ext == "c3d") {
        reference = j;
      } else {
        EXPECT_EQ(j, reference) << ext << (method == FbmMethod::kPaper ? " paper" : " auto");
      }
    }
  }
}

}  // namespace
}  // namespace fbm
