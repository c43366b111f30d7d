// fbm view: the page holds the capture, the model, the truth and the joints as written, decoded
// here independently of the page's own loader; bad input is one line, exit 2, nothing written.
// (The page in a real browser: tests/view/view_browser_test.sh.)
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fbm/core/fbm_model.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "fbm/io/model_io.h"
#include "tests/cli/run_fbm.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

using testing::RunFbm;
using testing::RunResult;

std::string ReadText(const std::string& path) {
  const auto b = ReadFileBytes(path);
  return std::string(b.begin(), b.end());
}

// The text of <script ... id="ID" ...>TEXT</script>.
std::string ScriptBlock(const std::string& html, const std::string& id) {
  const std::size_t tag = html.find("id=\"" + id + "\"");
  if (tag == std::string::npos) return "";
  const std::size_t open = html.find('>', tag) + 1;
  return html.substr(open, html.find("</script>", open) - open);
}

std::vector<float> DecodeFloats(const std::string& b64) {
  std::vector<unsigned char> bytes;
  unsigned v = 0;
  int bits = 0;
  for (char c : b64) {
    int d;
    if (c >= 'A' && c <= 'Z') d = c - 'A';
    else if (c >= 'a' && c <= 'z') d = c - 'a' + 26;
    else if (c >= '0' && c <= '9') d = c - '0' + 52;
    else if (c == '+') d = 62;
    else if (c == '/') d = 63;
    else continue;  // '=' padding
    v = (v << 6) | static_cast<unsigned>(d);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes.push_back(static_cast<unsigned char>((v >> bits) & 0xff));
    }
  }
  std::vector<float> out(bytes.size() / 4);
  std::memcpy(out.data(), bytes.data(), out.size() * 4);
  return out;
}

// A build without three.js (npm ci not run) has no fbm view: its tests skip, saying so.
#define SKIP_WITHOUT_VIEW()                                                                        \
  do {                                                                                             \
    const RunResult probe = RunFbm("view /nonexistent.c3d /nonexistent.json -o /nonexistent.html"); \
    if (probe.out.find("this build has no three.js") != std::string::npos) GTEST_SKIP() << probe.out; \
  } while (false)

struct Chain {
  std::string dir, capture, model, joints;
};

// A 3-segment chain with truth, a gap cut into one marker, its model and joints.
const Chain& ChainCase() {
  static const Chain c = [] {
    Chain k;
    k.dir = testing::TempPath("view_chain");
    EXPECT_EQ(RunFbm("synth -o " + k.dir + " --body chain --chain-segments 3 --motion rom --seconds 10 --noise 0.3 --seed 5").exit_code, 0);
    Capture cap = ReadCapture(k.dir + "/chain_rom.c3d");
    for (int f = 100; f < 140; ++f) cap.points.SetMissing(4, f);  // S1M1 occluded for 40 frames
    k.capture = k.dir + "/gapped.c3d";
    WriteCapture(cap, k.capture);
    k.model = k.dir + "/model.json";
    k.joints = k.dir + "/joints.json";
    EXPECT_EQ(RunFbm("infer " + k.capture + " -o " + k.model).exit_code, 0);
    EXPECT_EQ(RunFbm("joints " + k.capture + " " + k.model + " -o " + k.joints).exit_code, 0);
    return k;
  }();
  return c;
}

TEST(CliView, PageHoldsTheCaptureModelTruthAndJoints) {
  SKIP_WITHOUT_VIEW();
  const Chain& c = ChainCase();
  const std::string page = c.dir + "/view.html";
  const RunResult r = RunFbm("view " + c.capture + " " + c.model + " --joints " + c.joints + " --truth " + c.dir +
                             "/truth.json -o " + page);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("0 markers disagree with the truth"), std::string::npos) << r.out;
  const std::string html = ReadText(page);
  // Nothing from the network: no http(s) URL is loaded by the page (three.js's own comments
  // may name its site; no src= or import names one).
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("from 'http"), std::string::npos);
  const nlohmann::json meta = nlohmann::json::parse(ScriptBlock(html, "fbm-meta"));
  const FbmModel model = ReadModelJson(c.model);
  const Capture cap = ReadCapture(c.capture);
  ASSERT_EQ(meta["markers"].size(), model.markers.size());
  ASSERT_EQ(meta["groups"].size(), model.groups.size());
  EXPECT_EQ(meta["frames"], cap.NumFrames());
  EXPECT_EQ(meta["step"], 1);
  EXPECT_EQ(meta["static_frame"], model.static_frame);
  EXPECT_EQ(meta["root_group"], model.root_group);
  EXPECT_EQ(meta["truth"]["segments"].size(), 3u);
  for (std::size_t g = 0; g < model.groups.size(); ++g) {
    EXPECT_EQ(meta["groups"][g]["markers"].get<std::vector<int>>(), model.groups[g].markers);
    EXPECT_EQ(meta["groups"][g]["parent"], model.groups[g].parent);
  }
  for (std::size_t m = 0; m < model.markers.size(); ++m) {
    EXPECT_EQ(meta["markers"][m]["label"], model.markers[m]);
    EXPECT_EQ(meta["markers"][m]["group"], model.GroupOf(static_cast<int>(m)));
    EXPECT_EQ(meta["markers"][m]["flagged"], false);
  }
  // Positions: every sample as read, NaN in the gap, in the model's marker order.
  const std::vector<float> pos = DecodeFloats(ScriptBlock(html, "fbm-positions"));
  const int M = static_cast<int>(model.markers.size());
  ASSERT_EQ(pos.size(), 3u * M * cap.NumFrames());
  int gaps = 0;
  for (int m = 0; m < M; ++m) {
    const int k = cap.FindMarker(model.markers[static_cast<std::size_t>(m)]);
    for (int f = 0; f < cap.NumFrames(); ++f) {
      const float* p = &pos[3 * (static_cast<std::size_t>(f) * M + m)];
      if (!cap.points.IsValid(k, f)) {
        EXPECT_TRUE(std::isnan(p[0]) && std::isnan(p[1]) && std::isnan(p[2]));
        ++gaps;
        continue;
      }
      const float* q = cap.points.MarkerData(k) + 3 * f;
      ASSERT_EQ(p[0], q[0]);
      ASSERT_EQ(p[1], q[1]);
      ASSERT_EQ(p[2], q[2]);
    }
  }
  EXPECT_EQ(gaps, 40);
  // Pair statistics to the group's initial marker: R^E of a rigid pair is small.
  for (const auto& e : meta["markers"]) {
    if (e["label"] != e["initial"]) {
      EXPECT_LT(e["distance_range_mm"].get<double>(), 5.0) << e.dump();
    }
  }
  // Joint centres: one track per usable joint; each centre rides within a few mm of where the
  // joint fit put it relative to its parent (here: near both groups' markers).
  const auto jbytes = ReadFileBytes(c.joints);
  const nlohmann::json joints = nlohmann::json::parse(std::string(jbytes.begin(), jbytes.end()));
  ASSERT_EQ(meta["joints"].size(), joints["joints"].size());
  const int tracks = meta["joint_tracks"];
  EXPECT_EQ(tracks, 2);
  const std::vector<float> jw = DecodeFloats(ScriptBlock(html, "fbm-joints"));
  ASSERT_EQ(jw.size(), 3u * tracks * cap.NumFrames());
  // A centre is drawn wherever its carrying segment has a pose: everywhere but, for a segment
  // that holds the occluded marker, the 40 frames where two of its three markers are left.
  for (int t = 0; t < tracks; ++t) {
    for (int f = 0; f < cap.NumFrames(); ++f) {
      const bool drawn = std::isfinite(jw[3 * (static_cast<std::size_t>(f) * tracks + t)]);
      EXPECT_TRUE(drawn || (f >= 100 && f < 140)) << "track " << t << " frame " << f;
    }
  }
}

TEST(CliView, StepKeepsEveryNthFrame) {
  SKIP_WITHOUT_VIEW();
  const Chain& c = ChainCase();
  const std::string page = c.dir + "/view_step.html";
  ASSERT_EQ(RunFbm("view " + c.capture + " " + c.model + " --step 3 -o " + page).exit_code, 0);
  const std::string html = ReadText(page);
  const nlohmann::json meta = nlohmann::json::parse(ScriptBlock(html, "fbm-meta"));
  const Capture cap = ReadCapture(c.capture);
  EXPECT_EQ(meta["step"], 3);
  EXPECT_EQ(meta["frames"], (cap.NumFrames() + 2) / 3);
  EXPECT_TRUE(meta["truth"].is_null());
  EXPECT_TRUE(meta["joints"].is_null());
  const std::vector<float> pos = DecodeFloats(ScriptBlock(html, "fbm-positions"));
  const int M = cap.NumMarkers(), f = 2 * 3;  // page frame 2 is capture frame 6
  const int k = cap.FindMarker(meta["markers"][0]["label"]);
  EXPECT_EQ(pos[3 * (2 * static_cast<std::size_t>(M) + 0)], cap.points.MarkerData(k)[3 * f]);
}

TEST(CliView, MarkersInTheWrongGroupAreFlagged) {
  SKIP_WITHOUT_VIEW();
  const Chain& c = ChainCase();
  FbmModel model = ReadModelJson(c.model);
  ASSERT_EQ(model.groups.size(), 3u);
  // S1M0 moved into S0's group: it disagrees with the truth, its old group-mates do not.
  const int moved = model.groups[1].markers[0];
  model.groups[1].markers.erase(model.groups[1].markers.begin());
  model.groups[1].initial = model.groups[1].markers[0];
  model.groups[0].markers.push_back(moved);
  const std::string wrong = c.dir + "/wrong_model.json", page = c.dir + "/view_wrong.html";
  WriteModelJson(model, wrong);
  const RunResult r = RunFbm("view " + c.capture + " " + wrong + " --truth " + c.dir + "/truth.json -o " + page);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("1 markers disagree with the truth"), std::string::npos) << r.out;
  const nlohmann::json meta = nlohmann::json::parse(ScriptBlock(ReadText(page), "fbm-meta"));
  for (std::size_t m = 0; m < meta["markers"].size(); ++m) {
    EXPECT_EQ(meta["markers"][m]["flagged"], static_cast<int>(m) == moved) << meta["markers"][m]["label"];
  }
}

TEST(CliView, BadInputIsOneLineExit2AndNoPage) {
  SKIP_WITHOUT_VIEW();
  const Chain& c = ChainCase();
  const std::string other = testing::TempPath("view_other.c3d"), page = testing::TempPath("never_view.html");
  WriteCapture(testing::MakeRandomCapture({.num_markers = 4, .num_frames = 50, .seed = 41}), other);
  const auto refused = [&](const std::string& args, const std::string& expect) {
    const RunResult r = RunFbm("view " + args + " -o " + page);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_NE(r.out.find(expect), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(page)) << args;
  };
  refused(other + " " + c.model, other + ": no marker 'S0M0' of " + c.model);
  refused(c.capture + " " + c.capture, c.capture);                                   // not a model
  refused(c.capture + " " + c.model + " --joints " + c.model, c.model + ": not a joints.json");
  refused(c.capture + " " + c.model + " --truth " + c.model, c.model);               // not a truth
  refused(c.capture + " " + c.model + " --step -1", "--step");
  // A joints.json whose values have the wrong types: the file's error, exit 2.
  {
    const auto bytes = ReadFileBytes(c.joints);
    nlohmann::json j = nlohmann::json::parse(std::string(bytes.begin(), bytes.end()));
    j["joints"][0]["usable"] = "yes";
    const std::string bad = testing::TempPath("view_bad_joints.json");
    WriteFileAtomically(bad, j.dump());
    refused(c.capture + " " + c.model + " --joints " + bad, bad + ": not a joints.json of fbm joints");
  }
  // joints.json of another model: a chain of 4 segments.
  const std::string dir4 = testing::TempPath("view_chain4");
  ASSERT_EQ(RunFbm("synth -o " + dir4 + " --body chain --chain-segments 4 --motion rom --seconds 10 --seed 2").exit_code, 0);
  ASSERT_EQ(RunFbm("infer " + dir4 + "/chain_rom.c3d -o " + dir4 + "/model.json").exit_code, 0);
  ASSERT_EQ(RunFbm("joints " + dir4 + "/chain_rom.c3d " + dir4 + "/model.json -o " + dir4 + "/joints.json").exit_code, 0);
  refused(c.capture + " " + c.model + " --joints " + dir4 + "/joints.json", "joints of another model");
  // The output is an input: refused before anything is read, the input untouched.
  const auto before = ReadFileBytes(c.model);
  const RunResult self = RunFbm("view " + c.capture + " " + c.model + " -o " + c.model);
  EXPECT_EQ(self.exit_code, 2) << self.out;
  EXPECT_EQ(ReadFileBytes(c.model), before);
}

// The size bound: a 43-marker 6 000-frame capture (the demo's human) well under 10 MB.
TEST(CliView, DemoSizedPageIsWellUnder10Mb) {
  SKIP_WITHOUT_VIEW();
  const std::string dir = testing::TempPath("view_human");
  ASSERT_EQ(RunFbm("synth -o " + dir + " --body human --motion rom --seconds 60 --seed 7").exit_code, 0);
  ASSERT_EQ(RunFbm("infer " + dir + "/human_rom.c3d -o " + dir + "/model.json").exit_code, 0);
  const RunResult r = RunFbm("view " + dir + "/human_rom.c3d " + dir + "/model.json --truth " + dir + "/truth.json -o " + dir + "/view.html");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto size = std::filesystem::file_size(dir + "/view.html");
  EXPECT_LT(size, 7'000'000u) << r.out;
}

}  // namespace
}  // namespace fbm
