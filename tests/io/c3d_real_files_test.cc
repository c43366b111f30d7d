// Conformance on the real recordings of ../shared/data/real (skipped when they are absent).
// Expected counts and valid fractions are those of each folder's PROVENANCE.md, which were
// obtained with an independent inspector.
#include <cmath>
#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "fbm/io/c3d_reader.h"
#include "fbm/io/c3d_writer.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

using testing::RealFile;

// PROVENANCE.md rounds valid fractions to 4 decimals.
constexpr double kFractionTolerance = 5e-5;
// Float storage of coordinates up to ~10 m: 24-bit mantissa.
constexpr double kFloatTolerance_mm = 2e-3;

double ValidFraction(const Capture& c) {
  return static_cast<double>(c.points.NumValidSamples()) / (static_cast<double>(c.NumMarkers()) * c.NumFrames());
}

struct Expected {
  const char* file;
  int points;  // kept + excluded
  int frames;
  double valid_fraction;  // < 0: not compared (exclusions change the denominator)
};

class RealC3d : public ::testing::TestWithParam<Expected> {};

TEST_P(RealC3d, LoadsWithTheDocumentedShape) {
  const Expected e = GetParam();
  const std::string path = RealFile(e.file);
  FBM_REQUIRE_REAL_FILE(path);
  const Capture cap = ReadC3d(path);
  EXPECT_EQ(cap.NumMarkers() + static_cast<int>(cap.source.excluded_points.size()), e.points);
  EXPECT_EQ(cap.NumFrames(), e.frames);
  if (e.valid_fraction >= 0) {
    EXPECT_NEAR(ValidFraction(cap), e.valid_fraction, kFractionTolerance);
  }
  const std::set<std::string> unique(cap.labels.begin(), cap.labels.end());
  EXPECT_EQ(unique.size(), cap.labels.size());
  EXPECT_GT(cap.rate_hz, 0);
}

TEST_P(RealC3d, FloatRoundTripKeepsEverySample) {
  const std::string path = RealFile(GetParam().file);
  FBM_REQUIRE_REAL_FILE(path);
  const Capture cap = ReadC3d(path);
  const std::string bytes = EncodeC3d(cap);
  const Capture back = ParseC3d({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, "rt.c3d");
  ASSERT_EQ(back.labels, cap.labels);
  ASSERT_EQ(back.NumFrames(), cap.NumFrames());
  EXPECT_EQ(back.first_frame, cap.first_frame);
  for (int m = 0; m < cap.NumMarkers(); ++m) {
    for (int f = 0; f < cap.NumFrames(); ++f) {
      ASSERT_EQ(back.points.IsValid(m, f), cap.points.IsValid(m, f));
      if (cap.points.IsValid(m, f)) {
        ASSERT_LE((back.points.Position(m, f) - cap.points.Position(m, f)).cwiseAbs().maxCoeff(), kFloatTolerance_mm);
      }
    }
  }
  for (const auto& g : cap.c3d_parameters.groups) EXPECT_NE(back.c3d_parameters.FindGroup(g.name), nullptr) << g.name;
}

INSTANTIATE_TEST_SUITE_P(
    AllFiles, RealC3d,
    ::testing::Values(
        Expected{"c3d-org-samples/sample_01/Eb015pi.c3d", 26, 450, 0.9807},
        Expected{"c3d-org-samples/sample_01/Eb015pr.c3d", 26, 450, 0.9807},
        Expected{"c3d-org-samples/sample_01/Eb015si.c3d", 26, 450, 0.9807},
        Expected{"c3d-org-samples/sample_01/Eb015sr.c3d", 26, 450, 0.9807},
        Expected{"c3d-org-samples/sample_01/Eb015vi.c3d", 26, 450, 0.9807},
        Expected{"c3d-org-samples/sample_01/Eb015vr.c3d", 26, 450, 0.9807},
        Expected{"c3d-org-samples/sample_02/pc_int.c3d", 36, 89, 0.9288},
        Expected{"c3d-org-samples/sample_02/pc_real.c3d", 36, 89, 0.9288},
        Expected{"c3d-org-samples/sample_02/dec_int.c3d", 36, 89, 0.9288},
        Expected{"c3d-org-samples/sample_02/dec_real.c3d", 36, 89, 0.9288},
        Expected{"c3d-org-samples/sample_02/sgi_int.c3d", 36, 89, 0.9288},
        Expected{"c3d-org-samples/sample_02/sgi_real.c3d", 36, 89, 0.9288},
        Expected{"c3d-org-samples/sample_08/TESTAPI.c3d", 26, 450, 0.9807},
        Expected{"c3d-org-samples/sample_08/TESTBPI.c3d", 26, 450, 0.9807},
        Expected{"c3d-org-samples/sample_08/TESTCPI.c3d", 26, 450, 0.9807},
        Expected{"c3d-org-samples/sample_08/TESTDPI.c3d", 26, 450, 0.9807},
        Expected{"c3d-org-samples/sample_13/Dance.c3d", 40, 499, 1.0},
        Expected{"c3d-org-samples/sample_13/Dance1.c3d", 40, 498, 1.0},
        Expected{"c3d-org-samples/sample_16/giant.c3d", 29, 355, 0.0},
        Expected{"c3d-org-samples/sample_33/bigparlove.c3d", 205, 323, -1},
        Expected{"c3d-org-samples/sample_37/ART-Human_real.c3d", 63, 966, 1.0},
        Expected{"c3d-org-samples/sample_04/sub_labels.c3d", 114, 333, -1},
        Expected{"c3d-org-samples/sample_00/Motion_Analysis_Corporation/Sample_Jump2.c3d", 51, 264, 1.0},
        Expected{"btkdata/FunctionalLHip.c3d", 74, 1577, 0.4865},
        Expected{"btkdata/FunctionalStatic.c3d", 116, 655, -1},
        Expected{"btkdata/PiG_Motion-FlatFoot-Full.c3d", 193, 315, -1},
        Expected{"btkdata/mocap36.c3d", 36, 1380, 0.8341},
        Expected{"ezc3d-testfiles/Qualisys.c3d", 55, 340, 1.0},
        Expected{"ezc3d-testfiles/Vicon.c3d", 51, 580, 0.9897}),
    [](const ::testing::TestParamInfo<Expected>& info) {
      std::string name = std::filesystem::path(info.param.file).stem().string();
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

TEST(RealC3dSuite, EveryC3dFileUnderTheDataDirLoads) {
  const std::string dir = DataDir();
  FBM_REQUIRE_REAL_FILE(dir);
  int n = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.path().extension() != ".c3d") continue;
    ++n;
    EXPECT_NO_THROW(ReadC3d(entry.path().string())) << entry.path();
  }
  EXPECT_GE(n, 29);
}

// The six files of a set hold one capture in six encodings: equal to within one POINT:SCALE step.
void ExpectSameCapture(const std::vector<std::string>& files) {
  const std::string ref_path = RealFile(files[0]);
  FBM_REQUIRE_REAL_FILE(ref_path);
  const Capture ref = ReadC3d(ref_path);
  const double quantum = ref.c3d_point_scale;  // the int16 files' POINT:SCALE
  for (const auto& f : files) {
    const Capture c = ReadC3d(RealFile(f));
    ASSERT_EQ(c.labels, ref.labels) << f;
    ASSERT_EQ(c.NumFrames(), ref.NumFrames()) << f;
    EXPECT_NEAR(c.c3d_point_scale, quantum, 1e-6) << f;
    for (int m = 0; m < c.NumMarkers(); ++m) {
      for (int fr = 0; fr < c.NumFrames(); ++fr) {
        ASSERT_EQ(c.points.IsValid(m, fr), ref.points.IsValid(m, fr)) << f;
        if (!c.points.IsValid(m, fr)) continue;
        ASSERT_LE((c.points.Position(m, fr) - ref.points.Position(m, fr)).cwiseAbs().maxCoeff(), quantum + 1e-6) << f;
      }
    }
  }
}

TEST(RealC3dSuite, Sample01SixVariantsAgree) {
  ExpectSameCapture({"c3d-org-samples/sample_01/Eb015pi.c3d", "c3d-org-samples/sample_01/Eb015pr.c3d",
                     "c3d-org-samples/sample_01/Eb015si.c3d", "c3d-org-samples/sample_01/Eb015sr.c3d",
                     "c3d-org-samples/sample_01/Eb015vi.c3d", "c3d-org-samples/sample_01/Eb015vr.c3d"});
}

TEST(RealC3dSuite, Sample02SixVariantsAgree) {
  ExpectSameCapture({"c3d-org-samples/sample_02/pc_int.c3d", "c3d-org-samples/sample_02/pc_real.c3d",
                     "c3d-org-samples/sample_02/dec_int.c3d", "c3d-org-samples/sample_02/dec_real.c3d",
                     "c3d-org-samples/sample_02/sgi_int.c3d", "c3d-org-samples/sample_02/sgi_real.c3d"});
}

TEST(RealC3dSuite, Sample01FirstSampleResidualAndCameraMask) {
  // PROVENANCE.md: (2983, 2722, 449) x 0.08333 mm; residual word 15888 = mask 62, residual 16 steps.
  for (const char* v : {"pi", "pr", "si", "sr", "vi", "vr"}) {
    const std::string path = RealFile(std::string("c3d-org-samples/sample_01/Eb015") + v + ".c3d");
    FBM_REQUIRE_REAL_FILE(path);
    const Capture c = ReadC3d(path);
    ASSERT_TRUE(c.points.IsValid(0, 0));
    const Eigen::Vector3d p = c.points.Position(0, 0);
    EXPECT_NEAR(p.x(), 248.583, 1e-3) << v;
    EXPECT_NEAR(p.y(), 226.833, 1e-3) << v;
    EXPECT_NEAR(p.z(), 37.417, 1e-3) << v;
    EXPECT_EQ(c.camera_masks[0], 62) << v;
    EXPECT_EQ(c.residual_steps[0], 16) << v;
    EXPECT_NEAR(c.ResidualMm(0, 0), 1.333, 1e-3) << v;
  }
}

TEST(RealC3dSuite, WrongDataStartParameterLosesToTheHeader) {
  for (const char* f : {"c3d-org-samples/sample_13/Dance.c3d", "c3d-org-samples/sample_13/Dance1.c3d"}) {
    const std::string path = RealFile(f);
    FBM_REQUIRE_REAL_FILE(path);
    const Capture c = ReadC3d(path);
    bool warned = false;
    for (const auto& w : c.source.warnings) warned |= w.find("DATA_START") != std::string::npos;
    EXPECT_TRUE(warned) << f;
    EXPECT_NEAR(ValidFraction(c), 1.0, 0.0);
  }
}

TEST(RealC3dSuite, SubjectPrefixesAreKeptUnlessStripped) {
  const std::string path = RealFile("c3d-org-samples/sample_04/sub_labels.c3d");
  FBM_REQUIRE_REAL_FILE(path);
  const Capture kept = ReadC3d(path);
  EXPECT_EQ(kept.labels[0].rfind("Matt:", 0), 0u) << kept.labels[0];
  ReadOptions o;
  o.strip_subject_prefix = true;
  const Capture stripped = ReadC3d(path, o);
  for (const auto& l : stripped.labels) EXPECT_EQ(l.find("Matt:"), std::string::npos) << l;
}

TEST(RealC3dSuite, ViconModelOutputsAreExcludedByDefault) {
  const std::string path = RealFile("btkdata/PiG_Motion-FlatFoot-Full.c3d");
  FBM_REQUIRE_REAL_FILE(path);
  const Capture c = ReadC3d(path);
  EXPECT_EQ(c.source.excluded_points.size(), 80u);
  EXPECT_EQ(c.FindMarker("LKneeAngles"), -1);
  EXPECT_GE(c.FindMarker("LASI"), 0);
  ReadOptions o;
  o.keep_non_markers = true;
  const Capture all = ReadC3d(path, o);
  EXPECT_EQ(all.NumMarkers(), 193);
  EXPECT_GE(all.FindMarker("LKneeAngles"), 0);
}

TEST(RealC3dSuite, DuplicateLabelsAreMadeUniqueWithAWarning) {
  const std::string path = RealFile("c3d-org-samples/sample_00/Motion_Analysis_Corporation/Sample_Jump2.c3d");
  FBM_REQUIRE_REAL_FILE(path);
  const Capture c = ReadC3d(path);
  EXPECT_GE(c.FindMarker("RKNE"), 0);
  EXPECT_GE(c.FindMarker("RKNE_2"), 0);
  bool warned = false;
  for (const auto& w : c.source.warnings) warned |= w.find("duplicate label 'RKNE'") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(RealC3dSuite, AllInvalidPointsAreKeptAndMissingUnitsRecorded) {
  const std::string path = RealFile("c3d-org-samples/sample_16/giant.c3d");
  FBM_REQUIRE_REAL_FILE(path);
  const Capture c = ReadC3d(path);
  EXPECT_EQ(c.NumMarkers(), 29);
  EXPECT_EQ(c.points.NumValidSamples(), 0);
  EXPECT_EQ(c.source.units_text, "");
}

TEST(RealC3dSuite, MalformedLabelDescriptionIsSurvived) {
  const std::string path = RealFile("btkdata/mocap36.c3d");
  FBM_REQUIRE_REAL_FILE(path);
  const Capture c = ReadC3d(path);
  ASSERT_EQ(c.NumMarkers(), 36);
  for (const auto& l : c.labels) EXPECT_EQ(l.rfind("Skeleton_", 0), 0u) << l;
}

TEST(RealC3dSuite, ByteSwappedParameterPointerIsRepaired) {
  const std::string path = RealFile("c3d-org-samples/sample_02/sgi_real.c3d");
  FBM_REQUIRE_REAL_FILE(path);
  const Capture c = ReadC3d(path);
  bool warned = false;
  for (const auto& w : c.source.warnings) warned |= w.find("pointer") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_NE(c.c3d_parameters.FindGroup("FPLOC"), nullptr);
}

}  // namespace
}  // namespace fbm
