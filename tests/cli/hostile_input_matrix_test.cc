// The hostile-input matrix of README ("Hostile input"): one test per row, each through the fbm
// binary as a user meets it, each with its exact outcome (a defined result, or one line naming
// the file and exit code 2) and no output file left behind on failure.
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fbm/io/c3d_writer.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "fbm/io/model_io.h"
#include "fbm/io/trc.h"
#include "fbm/io/tsv.h"
#include "fbm/synth/rigid_chain.h"
#include "tests/cli/run_fbm.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

using testing::RunFbm;
using testing::RunResult;
using Groups = std::set<std::set<std::string>>;

// Three rigid segments of three markers, hinged, moving for 8 s at 50 Hz with 0.3 mm noise.
Capture Chain() {
  synth::RigidChainOptions o;
  o.num_segments = 3;
  o.markers_per_segment = 3;
  o.seconds = 8.0;
  o.rate_hz = 50.0;
  o.noise_mm = 0.3;
  o.seed = 5;
  return synth::GenerateRigidChain(o);
}

// The capture with only `markers`, or only the first `frames` frames, or one more marker.
Capture Markers(const Capture& c, const std::vector<int>& markers) {
  Capture out;
  out.rate_hz = c.rate_hz;
  out.points = c.points.SelectMarkers(markers);
  for (int m : markers) out.labels.push_back(c.labels[static_cast<std::size_t>(m)]);
  return out;
}

Capture FirstFrames(const Capture& c, int frames) {
  Capture out;
  out.rate_hz = c.rate_hz;
  out.labels = c.labels;
  out.points = Trajectories(c.NumMarkers(), frames);
  for (int m = 0; m < c.NumMarkers(); ++m) {
    for (int f = 0; f < frames; ++f) {
      if (c.points.IsValid(m, f)) out.points.SetPosition(m, f, c.points.Position(m, f));
    }
  }
  return out;
}

Capture WithMarker(const Capture& c, const std::string& label, const Eigen::Vector3d& fixed_at) {
  Capture out;
  out.rate_hz = c.rate_hz;
  out.labels = c.labels;
  out.labels.push_back(label);
  out.points = Trajectories(c.NumMarkers() + 1, c.NumFrames());
  for (int f = 0; f < c.NumFrames(); ++f) {
    for (int m = 0; m < c.NumMarkers(); ++m) {
      if (c.points.IsValid(m, f)) out.points.SetPosition(m, f, c.points.Position(m, f));
    }
    out.points.SetPosition(c.NumMarkers(), f, fixed_at);
  }
  return out;
}

std::string Write(const Capture& c, const std::string& name) {
  const std::string path = testing::TempPath(name);
  WriteCapture(c, path);
  return path;
}

std::string WriteText(const std::string& text, const std::string& name) {
  const std::string path = testing::TempPath(name);
  WriteFileAtomically(path, text);
  return path;
}

Groups GroupsOf(const std::string& model_path) {
  const FbmModel m = ReadModelJson(model_path);
  Groups g;
  for (const auto& group : m.groups) {
    std::set<std::string> labels;
    for (int k : group.markers) labels.insert(m.markers[static_cast<std::size_t>(k)]);
    g.insert(labels);
  }
  return g;
}

const Groups& ChainGroups() {
  static const Groups g = [] {
    const std::string model = testing::TempPath("chain-model.json");
    const RunResult r = RunFbm("infer " + Write(Chain(), "chain.c3d") + " --method auto -o " + model);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return GroupsOf(model);
  }();
  return g;
}

// One line "fbm: error: PATH: ..." and exit code 2, and `output` (when given) not written.
void ExpectOneLineError(const RunResult& r, const std::string& path, const std::string& what,
                        const std::string& output = "") {
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out.rfind("fbm: error: " + path + ": ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find(what), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "more than one line: " << r.out;
  if (!output.empty()) {
    EXPECT_FALSE(std::filesystem::exists(output)) << output;
  }
}

TEST(HostileInputMatrix, ChainBaseline) {
  // The reference the rows below compare with: the chain's three segments.
  EXPECT_EQ(ChainGroups().size(), 3u);
}

TEST(HostileInputMatrix, EmptyFile) {
  for (const char* ext : {"c3d", "trc", "tsv"}) {
    const std::string path = WriteText("", std::string("empty.") + ext), out = testing::TempPath("empty-model.json");
    ExpectOneLineError(RunFbm("infer " + path + " -o " + out), path, "empty file", out);
  }
}

TEST(HostileInputMatrix, TruncatedAtEveryBlockBoundary) {
  const std::string full = EncodeC3d(Chain());
  for (std::size_t cut = 512; cut < full.size(); cut += 512) {
    const std::string path = WriteText(full.substr(0, cut), "cut.c3d"), out = testing::TempPath("cut.trc");
    ExpectOneLineError(RunFbm("convert " + path + " " + out), path, "truncated", out);
  }
}

TEST(HostileInputMatrix, ADirectory) {
  const std::string dir = testing::TempPath("folder.c3d");
  std::filesystem::create_directories(dir);
  ExpectOneLineError(RunFbm("info " + dir), dir, "is a directory, not a file");
}

TEST(HostileInputMatrix, AFifoDoesNotWaitForAWriter) {
  const std::string fifo = testing::TempPath("pipe.trc");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto t0 = std::chrono::steady_clock::now();
  ExpectOneLineError(RunFbm("info " + fifo), fifo, "not a regular file (a FIFO, socket or device)");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));
  std::filesystem::remove(fifo);
}

TEST(HostileInputMatrix, AFileWithoutReadPermission) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root, who may read any file: the row cannot be shown";
  const std::string path = Write(Chain(), "secret.c3d");
  ASSERT_EQ(::chmod(path.c_str(), 0), 0);
  ExpectOneLineError(RunFbm("info " + path), path, "cannot open: Permission denied");
}

TEST(HostileInputMatrix, NanAndInfCellsInTrcAndTsvAreGaps) {
  Capture c = Chain();
  // Sentinel x coordinates, replaced in the text by what other writers put in cells.
  c.points.SetPosition(1, 10, {11111.5, 0.0, 0.0});
  c.points.SetPosition(2, 20, {22222.5, 0.0, 0.0});
  c.points.SetPosition(4, 30, {33333.5, 0.0, 0.0});
  auto replace = [](std::string s, const std::string& from, const std::string& to) {
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  for (const std::string ext : {"trc", "tsv"}) {
    std::string text = ext == "trc" ? EncodeTrc(c, "cells.trc") : EncodeTsv(c);
    text = replace(replace(replace(text, "11111.5", "NaN"), "22222.5", "inf"), "33333.5", "-Infinity");
    const std::string path = WriteText(text, "cells." + ext);
    const Capture read = ReadCapture(path);
    EXPECT_FALSE(read.points.IsValid(1, 10));
    EXPECT_FALSE(read.points.IsValid(2, 20));
    EXPECT_FALSE(read.points.IsValid(4, 30));
    EXPECT_EQ(read.points.NumValidSamples(), c.points.NumValidSamples() - 3);
    const std::string model = testing::TempPath("cells-model.json");
    const RunResult r = RunFbm("infer " + path + " --method auto -o " + model);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_EQ(GroupsOf(model), ChainGroups()) << ext;
  }
}

TEST(HostileInputMatrix, DuplicateAndEmptyLabels) {
  Capture c = Chain();
  c.labels[1] = c.labels[0];  // a duplicate
  c.labels[4] = "";           // no name
  for (const std::string ext : {"c3d", "trc", "tsv"}) {
    // The C3D writer writes labels as they are; TRC and TSV text is written by hand here, as
    // fbm's own writers refuse an empty label.
    std::string path;
    if (ext == "c3d") {
      path = testing::TempPath("labels.c3d");
      WriteFileAtomically(path, EncodeC3d(c));
    } else {
      Capture named = c;
      named.labels[4] = "EMPTY_LABEL";
      named.labels[1] = "DUP_LABEL";
      std::string text = ext == "trc" ? EncodeTrc(named, "labels.trc") : EncodeTsv(named);
      text.replace(text.find("EMPTY_LABEL"), 11, "");
      text.replace(text.find("DUP_LABEL"), 9, c.labels[0]);
      path = WriteText(text, "labels." + ext);
    }
    const RunResult info = RunFbm("info " + path);
    EXPECT_EQ(info.exit_code, 0) << info.out;
    EXPECT_NE(info.out.find("duplicate label '" + c.labels[0] + "' renamed '" + c.labels[0] + "_2'"), std::string::npos)
        << ext << ": " << info.out;
    // The unnamed marker keeps its place and its data, as Point5.
    const Capture read = ReadCapture(path);
    ASSERT_EQ(read.NumMarkers(), c.NumMarkers()) << ext;
    EXPECT_EQ(read.labels[4], "Point5") << ext;
    EXPECT_NEAR(read.points.Position(4, 0).x(), c.points.Position(4, 0).x(), 1e-3) << ext;
    EXPECT_NEAR(read.points.Position(8, 0).z(), c.points.Position(8, 0).z(), 1e-3) << ext;
  }
}

TEST(HostileInputMatrix, AMarkerValidInOneFrameOnly) {
  Capture c = Chain();
  for (int f = 0; f < c.NumFrames(); ++f) {
    if (f != 7) c.points.SetMissing(8, f);
  }
  const std::string model = testing::TempPath("one-frame-marker.json");
  const RunResult r = RunFbm("infer " + Write(c, "one-frame-marker.c3d") + " --method auto -o " + model);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  const FbmModel m = ReadModelJson(model);
  ASSERT_EQ(m.unassigned.size(), 1u);
  EXPECT_EQ(m.markers[static_cast<std::size_t>(m.unassigned[0])], c.labels[8]);
  EXPECT_FALSE(m.notes.empty());
}

TEST(HostileInputMatrix, OneFrame) {
  const Capture c = Chain();
  const std::string path = Write(FirstFrames(c, 1), "one-frame.trc"), out = testing::TempPath("one-frame.json");
  ExpectOneLineError(RunFbm("infer " + path + " -o " + out), path, "too few frames (1)", out);
}

TEST(HostileInputMatrix, TwoMarkers) {
  // One pair cannot show a joint: a defined model of one group.
  const Capture c = Chain();
  const std::string model = testing::TempPath("two.json");
  const RunResult r = RunFbm("infer " + Write(Markers(c, {0, 1}), "two.c3d") + " --method auto -o " + model);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(GroupsOf(model).size(), 1u);
}

TEST(HostileInputMatrix, AllMarkersOnOneRigidBody) {
  const Capture c = Chain();
  for (const char* method : {"paper", "auto"}) {
    const std::string model = testing::TempPath(std::string("rigid-") + method + ".json");
    const RunResult r = RunFbm("infer " + Write(Markers(c, {3, 4, 5}), "rigid.c3d") + " --method " + method + " -o " + model);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_EQ(GroupsOf(model).size(), 1u) << method;
  }
}

TEST(HostileInputMatrix, AStaticCapture) {
  Capture c = Chain();
  for (int m = 0; m < c.NumMarkers(); ++m) {
    const Eigen::Vector3d p = c.points.Position(m, 0);
    for (int f = 0; f < c.NumFrames(); ++f) c.points.SetPosition(m, f, p);
  }
  const std::string path = Write(c, "static.c3d"), out = testing::TempPath("static.json");
  ExpectOneLineError(RunFbm("infer " + path + " -o " + out), path, "static capture", out);
}

TEST(HostileInputMatrix, AConstantMarkerBelongsToNoBodyPart) {
  // A marker that never moves while the body does (one left on the floor).
  const Capture with = WithMarker(Chain(), "FLOOR", {1500.0, 1500.0, 7.0});
  const std::string model = testing::TempPath("constant.json");
  const RunResult r = RunFbm("infer " + Write(with, "constant.c3d") + " --method auto -o " + model);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  const FbmModel m = ReadModelJson(model);
  ASSERT_EQ(m.unassigned.size(), 1u);
  EXPECT_EQ(m.markers[static_cast<std::size_t>(m.unassigned[0])], "FLOOR");
  EXPECT_EQ(GroupsOf(model), ChainGroups());
}

TEST(HostileInputMatrix, AMarkerThatTeleportsForOneFrame) {
  // Two markers of different segments swap places for one frame (a label swap): the outer
  // percentiles of R^E leave one frame in 400 out; the model is the clean capture's.
  Capture c = Chain();
  const Eigen::Vector3d a = c.points.Position(1, 100), b = c.points.Position(7, 100);
  c.points.SetPosition(1, 100, b);
  c.points.SetPosition(7, 100, a);
  const std::string model = testing::TempPath("teleport.json");
  const RunResult r = RunFbm("infer " + Write(c, "teleport.c3d") + " --method auto -o " + model);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(GroupsOf(model), ChainGroups());
}

TEST(HostileInputMatrix, EveryMarkerOccludedInSomeFrame) {
  Capture c = Chain();
  for (int m = 0; m < c.NumMarkers(); ++m) {
    for (int f = 10 * m; f < 10 * m + 5; ++f) c.points.SetMissing(m, f);  // each marker, its own frames
  }
  for (int m = 0; m < c.NumMarkers(); ++m) c.points.SetMissing(m, 200);  // and one frame without any
  const std::string model = testing::TempPath("occluded.json");
  const RunResult r = RunFbm("infer " + Write(c, "occluded.c3d") + " --method auto -o " + model);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(GroupsOf(model), ChainGroups());
}

TEST(HostileInputMatrix, OneMarkerOf100000Frames) {
  Capture c;
  c.points = Trajectories(1, 100000);
  c.labels = {"ONLY"};
  c.rate_hz = 100.0;
  for (int f = 0; f < c.NumFrames(); ++f) c.points.SetPosition(0, f, {0.01 * f, 0.0, 1000.0});
  const std::string path = Write(c, "one-marker.c3d"), out = testing::TempPath("one-marker.json");
  const auto t0 = std::chrono::steady_clock::now();
  ExpectOneLineError(RunFbm("infer " + path + " -o " + out), path, "at least 2 markers", out);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));
}

TEST(HostileInputMatrix, AnOutputInAMissingFolder) {
  const std::string in = Write(Chain(), "in.c3d"), out = testing::TempPath("no/such/folder/model.json");
  ExpectOneLineError(RunFbm("infer " + in + " -o " + out), out, "cannot write: the folder ", out);
  ExpectOneLineError(RunFbm("infer " + in + " -o " + out), out, "such/folder does not exist", out);
  const std::string trc = testing::TempPath("no/such/folder/out.trc");
  ExpectOneLineError(RunFbm("convert " + in + " " + trc), trc, "does not exist", trc);
}

TEST(HostileInputMatrix, AnOutputInAReadOnlyFolder) {
  const std::string in = Write(Chain(), "in-ro.c3d");
  std::string out;
  if (::geteuid() == 0) {
    out = "/proc/fbm-model.json";  // root may write any folder, but not create files in /proc
  } else {
    const std::string dir = testing::TempPath("read-only");
    std::filesystem::create_directories(dir);
    ASSERT_EQ(::chmod(dir.c_str(), 0555), 0);
    out = dir + "/model.json";
  }
  ExpectOneLineError(RunFbm("infer " + in + " -o " + out), out, "cannot write", out);
}

TEST(HostileInputMatrix, AnOutputThatIsTheInput) {
  const std::string in = Write(Chain(), "self.c3d");
  const auto before = ReadFileBytes(in);
  ExpectOneLineError(RunFbm("infer " + in + " -o " + in), in, "it is the input file");
  ExpectOneLineError(RunFbm("convert " + in + " " + in), in, "it is the input file");
  EXPECT_EQ(ReadFileBytes(in), before);
}

TEST(HostileInputMatrix, AbsurdHeaderCountsAreCheckedAgainstTheFileSize) {
  // Header word 2 (points) = 65 535: refused at once, as the file cannot hold them; header word 5
  // (last frame) = 65 535: the frame count is the largest of the header's and the parameters'
  // (POINT:FRAMES, TRIAL:ACTUAL_END_FIELD, which can claim 2^31) that the file's size confirms.
  const Capture c = Chain();
  const std::string bytes = EncodeC3d(c);
  auto with_word = [&](int offset) {
    std::string b = bytes;
    b[static_cast<std::size_t>(offset)] = static_cast<char>(0xFF);
    b[static_cast<std::size_t>(offset) + 1] = static_cast<char>(0xFF);
    return WriteText(b, "absurd.c3d");
  };
  auto t0 = std::chrono::steady_clock::now();
  const std::string points = with_word(2);
  ExpectOneLineError(RunFbm("info " + points), points, "frames of 65535 points need");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  t0 = std::chrono::steady_clock::now();
  const std::string frames = with_word(8);
  const RunResult r = RunFbm("info " + frames);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("frames:    " + std::to_string(c.NumFrames()) + " "), std::string::npos) << r.out;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
}

}  // namespace
}  // namespace fbm
