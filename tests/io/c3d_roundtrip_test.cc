// Write-then-read of generated captures, and the written file checked against the c3d.org
// specification by an independent walk of its header and parameter section.
#include <cmath>
#include <cstring>
#include <map>

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "fbm/io/c3d_reader.h"
#include "fbm/io/c3d_writer.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

// The residual unit goes through |POINT:SCALE| as a float: one float rounding of 0.1 mm, times
// at most 255 steps.
constexpr double kResidualTolerance = 1e-5;

std::span<const std::uint8_t> Bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

void ExpectSameSamples(const Capture& a, const Capture& b, double tolerance) {
  ASSERT_EQ(a.labels, b.labels);
  ASSERT_EQ(a.NumFrames(), b.NumFrames());
  for (int m = 0; m < a.NumMarkers(); ++m) {
    for (int f = 0; f < a.NumFrames(); ++f) {
      ASSERT_EQ(a.points.IsValid(m, f), b.points.IsValid(m, f)) << m << " " << f;
      if (!a.points.IsValid(m, f)) continue;
      if (tolerance == 0) {
        const Eigen::Vector3d d = a.points.Position(m, f) - b.points.Position(m, f);
        ASSERT_EQ(d, Eigen::Vector3d::Zero()) << m << " " << f << " diff " << d.transpose();
      } else {
        ASSERT_LE((a.points.Position(m, f) - b.points.Position(m, f)).cwiseAbs().maxCoeff(), tolerance);
      }
    }
  }
}

TEST(C3dRoundTrip, FloatIsExactWithGapsResidualsAndMasks) {
  const Capture cap = testing::MakeRandomCapture({.num_markers = 12, .num_frames = 500, .gap_fraction = 0.2, .seed = 3});
  const Capture back = ParseC3d(Bytes(EncodeC3d(cap)), "mem.c3d");
  ExpectSameSamples(cap, back, 0.0);
  EXPECT_DOUBLE_EQ(back.rate_hz, 100.0);
  EXPECT_EQ(back.source.storage, "float");
  for (int m = 0; m < cap.NumMarkers(); ++m) {
    for (int f = 0; f < cap.NumFrames(); ++f) {
      if (!cap.points.IsValid(m, f)) continue;
      const std::size_t i = static_cast<std::size_t>(m) * cap.NumFrames() + f;
      EXPECT_EQ(back.residual_steps[i], cap.residual_steps[i]);
      EXPECT_EQ(back.camera_masks[i], cap.camera_masks[i]);
      EXPECT_NEAR(back.ResidualMm(m, f), cap.ResidualMm(m, f), kResidualTolerance);
    }
  }
}

// keep_quality = false (what infer, joints, check, view and info read with): the same samples
// and metadata to the bit, without the residual and camera-mask arrays; in both storages.
TEST(C3dRoundTrip, WithoutQualityTheSamplesAreTheSame) {
  const Capture cap = testing::MakeRandomCapture({.num_markers = 9, .num_frames = 400, .gap_fraction = 0.2, .seed = 6});
  for (const C3dStorage storage : {C3dStorage::kFloat, C3dStorage::kInt16}) {
    const std::string bytes = EncodeC3d(cap, {.storage = storage});
    const Capture with = ParseC3d(Bytes(bytes), "mem.c3d");
    const Capture without = ParseC3d(Bytes(bytes), "mem.c3d", {.keep_quality = false});
    ASSERT_TRUE(with.HasQuality());
    EXPECT_FALSE(without.HasQuality());
    EXPECT_TRUE(without.camera_masks.empty());
    ExpectSameSamples(with, without, 0.0);
    EXPECT_EQ(with.rate_hz, without.rate_hz);
    EXPECT_EQ(with.c3d_point_scale, without.c3d_point_scale);
    EXPECT_EQ(with.source.storage, without.source.storage);
    EXPECT_EQ(with.source.warnings, without.source.warnings);
  }
}

TEST(C3dRoundTrip, Int16IsWithinQuantisation) {
  const Capture cap = testing::MakeRandomCapture({.num_markers = 5, .num_frames = 300, .seed = 4});
  const Capture back = ParseC3d(Bytes(EncodeC3d(cap, {.storage = C3dStorage::kInt16})), "mem.c3d");
  EXPECT_EQ(back.source.storage, "int16");
  // Half a quantisation step, plus the float storage of the value read back (2.4e-4 mm at 4 m).
  const double half_step = back.c3d_point_scale / 2 + 2.5e-4;
  ExpectSameSamples(cap, back, half_step);
}

TEST(C3dRoundTrip, MoreThan255LabelsUseLabels2) {
  const Capture cap = testing::MakeRandomCapture({.num_markers = 300, .num_frames = 4, .seed = 5});
  const std::string bytes = EncodeC3d(cap);
  const Capture back = ParseC3d(Bytes(bytes), "mem.c3d");
  EXPECT_EQ(back.labels, cap.labels);
  ASSERT_NE(back.c3d_parameters.Find("POINT", "LABELS2"), nullptr);
  EXPECT_EQ(back.c3d_parameters.Find("POINT", "LABELS")->AsStrings().size(), 255u);
  EXPECT_EQ(back.c3d_parameters.Find("POINT", "LABELS2")->AsStrings().size(), 45u);
}

TEST(C3dRoundTrip, MoreThan65535Frames) {
  Capture cap = testing::MakeRandomCapture({.num_markers = 2, .num_frames = 70001, .gap_fraction = 0.05, .seed = 6});
  cap.first_frame = 7;
  const Capture back = ParseC3d(Bytes(EncodeC3d(cap)), "mem.c3d");
  EXPECT_EQ(back.NumFrames(), 70001);
  EXPECT_EQ(back.first_frame, 7);
  ExpectSameSamples(cap, back, 0.0);
}

TEST(C3dRoundTrip, UnknownGroupsSurvive) {
  Capture cap = testing::MakeRandomCapture({.num_markers = 3, .num_frames = 10, .seed = 7});
  ParameterGroup& g = cap.c3d_parameters.Group("FBM_TEST");
  g.description = "a group no reader knows";
  Parameter p = Parameter::Floats("VALUES", {1.5f, -2.0f, 3.25f});
  p.description = "three floats";
  g.Set(p);
  g.Set(Parameter::Strings("NAMES", {"alpha", "beta"}));
  const Capture back = ParseC3d(Bytes(EncodeC3d(cap)), "mem.c3d");
  const Parameter* v = back.c3d_parameters.Find("FBM_TEST", "VALUES");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->description, "three floats");
  EXPECT_EQ(v->AsDouble(2), 3.25);
  EXPECT_EQ(back.c3d_parameters.FindGroup("FBM_TEST")->description, "a group no reader knows");
  EXPECT_EQ(back.c3d_parameters.Find("FBM_TEST", "NAMES")->AsStrings()[1], "beta");
  // ... and survive a second generation too.
  const Capture again = ParseC3d(Bytes(EncodeC3d(back)), "mem.c3d");
  EXPECT_EQ(again.c3d_parameters.Find("FBM_TEST", "VALUES")->data, v->data);
}

TEST(C3dRoundTrip, ZeroPositionIsKeptWhenAskedTo) {
  Capture cap = testing::MakeRandomCapture({.num_markers = 1, .num_frames = 3, .gap_fraction = 0, .seed = 8});
  cap.points.SetPosition(0, 1, Eigen::Vector3d::Zero());
  const std::string bytes = EncodeC3d(cap);
  EXPECT_FALSE(ParseC3d(Bytes(bytes), "m").points.IsValid(0, 1));  // default: (0,0,0) is a gap
  ReadOptions keep;
  keep.zero_is_missing = false;
  EXPECT_TRUE(ParseC3d(Bytes(bytes), "m", keep).points.IsValid(0, 1));
}

// --- the written file against the specification, read without our reader ---

std::uint16_t Word(const std::string& b, std::size_t byte) {
  return static_cast<std::uint16_t>(static_cast<std::uint8_t>(b[byte]) | (static_cast<std::uint8_t>(b[byte + 1]) << 8));
}
float FloatAt(const std::string& b, std::size_t byte) {
  float f;
  std::memcpy(&f, &b[byte], 4);
  return f;
}

TEST(C3dWriter, FollowsTheSpecification) {
  const Capture cap = testing::MakeRandomCapture({.num_markers = 7, .num_frames = 123, .seed = 9});
  const std::string b = EncodeC3d(cap);
  ASSERT_EQ(b.size() % 512, 0u);
  EXPECT_EQ(static_cast<std::uint8_t>(b[0]), 2);     // parameters in block 2
  EXPECT_EQ(static_cast<std::uint8_t>(b[1]), 0x50);  // C3D key
  EXPECT_EQ(Word(b, 2), 7);                          // word 2: points
  EXPECT_EQ(Word(b, 4), 0);                          // word 3: analog per frame
  EXPECT_EQ(Word(b, 6), 1);                          // word 4: first frame
  EXPECT_EQ(Word(b, 8), 123);                        // word 5: last frame
  EXPECT_LT(FloatAt(b, 12), 0.0f);                   // words 7-8: negative scale = float data
  EXPECT_EQ(FloatAt(b, 20), 100.0f);                 // words 11-12: rate
  EXPECT_EQ(Word(b, 2 * 149), 12345);                // word 150: 4-character labels
  const std::size_t p = 512;
  EXPECT_EQ(static_cast<std::uint8_t>(b[p + 1]), 0x50);
  EXPECT_EQ(static_cast<std::uint8_t>(b[p + 3]), 84);  // Intel
  const int blocks = static_cast<std::uint8_t>(b[p + 2]);
  const std::size_t data_start = Word(b, 16);  // word 9
  EXPECT_EQ(data_start, 2u + blocks);
  EXPECT_GE(b.size(), (data_start - 1) * 512 + 123u * 7 * 16);

  // Walk the entries by their pointers: every group named, every parameter in a known group,
  // the chain ends with a zero pointer inside the declared blocks.
  std::map<int, std::string> groups;
  std::map<std::string, std::pair<int, std::size_t>> params;  // name -> (group id, data byte)
  std::size_t pos = p + 4;
  bool ended = false;
  while (pos < p + 512u * blocks) {
    const auto nchars = static_cast<std::int8_t>(b[pos]);
    if (nchars == 0) break;
    const auto id = static_cast<std::int8_t>(b[pos + 1]);
    const std::string name = b.substr(pos + 2, std::abs(nchars));
    const std::size_t off = pos + 2 + std::abs(nchars);
    const std::uint16_t next = Word(b, off);
    if (id < 0) {
      groups[-id] = name;
    } else {
      params[std::to_string(id) + ":" + name] = {id, off + 2};
    }
    if (next == 0) {
      ended = true;
      break;
    }
    pos = off + next;
  }
  EXPECT_TRUE(ended);
  int point_id = 0;
  for (auto& [id, name] : groups) {
    if (name == "POINT") point_id = id;
  }
  ASSERT_NE(point_id, 0);
  for (auto& [key, v] : params) EXPECT_TRUE(groups.count(v.first)) << key;
  const std::string pre = std::to_string(point_id) + ":";
  for (const char* n : {"USED", "SCALE", "RATE", "DATA_START", "FRAMES", "LABELS", "DESCRIPTIONS", "UNITS"}) {
    EXPECT_TRUE(params.count(pre + n)) << n;
  }
  // POINT:USED is an int16 scalar: type 2, no dimensions, then the value.
  const std::size_t used = params[pre + "USED"].second;
  EXPECT_EQ(static_cast<std::int8_t>(b[used]), 2);
  EXPECT_EQ(static_cast<std::uint8_t>(b[used + 1]), 0);
  EXPECT_EQ(Word(b, used + 2), 7);
  const std::size_t ds = params[pre + "DATA_START"].second;
  EXPECT_EQ(Word(b, ds + 2), data_start);
  // A missing sample: coordinates 0, residual -1.
  for (int m = 0; m < 7; ++m) {
    for (int f = 0; f < 123; ++f) {
      const std::size_t at = (data_start - 1) * 512 + (static_cast<std::size_t>(f) * 7 + m) * 16;
      if (!cap.points.IsValid(m, f)) {
        EXPECT_EQ(FloatAt(b, at + 12), -1.0f);
        EXPECT_EQ(FloatAt(b, at), 0.0f);
      } else {
        EXPECT_EQ(FloatAt(b, at), static_cast<float>(cap.points.Position(m, f).x()));
      }
    }
  }
}

TEST(C3dWriter, RefusesLabelsC3dCannotHold) {
  Capture cap = testing::MakeRandomCapture({.num_markers = 1, .num_frames = 2, .seed = 1});
  cap.labels[0] = std::string(300, 'A');
  EXPECT_THROW(EncodeC3d(cap), Error);
}

}  // namespace
}  // namespace fbm
