// The fbm command line as a user meets it: exit codes, one-line errors, no partial output.
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "fbm/io/model_io.h"
#include "fbm/synth/rigid_chain.h"
#include "tests/cli/run_fbm.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

using testing::RunFbm;
using testing::RunResult;

std::string Generated(const std::string& name) {
  const std::string path = testing::TempPath(name);
  WriteCapture(testing::MakeRandomCapture({.num_markers = 4, .num_frames = 50, .seed = 41}), path);
  return path;
}

TEST(Cli, InfoPrintsTheSummary) {
  const RunResult r = RunFbm("info " + Generated("a.c3d"));
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("c3d (intel, float)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("M003"), std::string::npos);
}

TEST(Cli, InfoJsonIsJson) {
  const RunResult r = RunFbm("info --json " + Generated("b.trc"));
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("\"format\": \"trc\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"valid_fraction\""), std::string::npos);
}

TEST(Cli, BadInputIsOneLineAndExitCode2) {
  const std::string bad = testing::TempPath("bad.c3d");
  WriteFileAtomically(bad, std::string(600, 'x'));
  const RunResult r = RunFbm("info " + bad);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "fbm: error: " + bad + ": not a C3D file: byte 2 of the header is not 0x50\n");
  EXPECT_EQ(RunFbm("info /nonexistent.trc").exit_code, 2);
}

TEST(Cli, ConvertWritesNothingOnFailure) {
  const std::string bad = testing::TempPath("trunc.c3d");
  const auto good = ReadFileBytes(Generated("g.c3d"));
  WriteFileAtomically(bad, std::string(good.begin(), good.begin() + 1536));
  const std::string out = testing::TempPath("out.trc");
  const RunResult r = RunFbm("convert " + bad + " " + out);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("truncated"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
  const RunResult u = RunFbm("convert " + Generated("h.c3d") + " " + testing::TempPath("out.xyz"));
  EXPECT_EQ(u.exit_code, 2);
}

TEST(Cli, ConvertBetweenFormats) {
  const std::string in = Generated("c.c3d");
  const std::string trc = testing::TempPath("c.trc"), csv = testing::TempPath("c.csv"), c3d = testing::TempPath("c2.c3d");
  EXPECT_EQ(RunFbm("convert " + in + " " + trc).exit_code, 0);
  EXPECT_EQ(RunFbm("convert " + trc + " " + c3d + " --c3d-int").exit_code, 0);
  EXPECT_EQ(RunFbm("convert " + c3d + " " + csv).exit_code, 0);
  const Capture a = ReadCapture(in), b = ReadCapture(c3d);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.points.NumValidSamples(), b.points.NumValidSamples());
  EXPECT_EQ(b.source.storage, "int16");
}

TEST(Cli, UsageErrorsExitWith2) {
  EXPECT_EQ(RunFbm("").exit_code, 2);
  EXPECT_EQ(RunFbm("info").exit_code, 2);
  EXPECT_EQ(RunFbm("--help").exit_code, 0);
}

// fbm has the commands that do not fit joint centres and runs fbm-full for the others: every
// command answers from fbm, and help lists them all.
TEST(Cli, EveryCommandRunsFromFbm) {
  const RunResult help = RunFbm("--help");
  ASSERT_EQ(help.exit_code, 0) << help.out;
  for (const char* command : {"info", "convert", "infer", "joints", "synth", "score", "gmm", "demo", "sweep", "view", "fill", "check"}) {
    EXPECT_NE(help.out.find(std::string("  ") + command + " "), std::string::npos) << command << " missing from\n" << help.out;
    const RunResult r = RunFbm(std::string(command) + " --help");
    EXPECT_EQ(r.exit_code, 0) << command << ": " << r.out;
    EXPECT_NE(r.out.find(std::string("Usage: fbm ") + command), std::string::npos) << r.out;
  }
  EXPECT_EQ(RunFbm("--version").out, std::string(FBM_VERSION) + "\n");
}

// The output of a command run with the dynamic loader's trace of the libraries it loads.
std::string LibrariesLoaded(const std::string& binary, const std::string& args) {
  return testing::RunCommand("LD_DEBUG=libs " + binary + " " + args).out;
}

// The commands without joint centres start without the shared libraries Ceres needs (glog,
// SuiteSparse's CHOLMOD, LAPACK, ...); those with them load them (through fbm-full), which shows
// that the trace would tell.
TEST(Cli, CommandsWithoutJointCentresStartWithoutCeres) {
  const std::string file = Generated("startup.c3d");
  for (const char* library : {"libglog", "libcholmod", "liblapack"}) {
    EXPECT_EQ(LibrariesLoaded(FBM_BINARY, "info " + file).find(library), std::string::npos) << library;
    EXPECT_EQ(LibrariesLoaded(FBM_BINARY, "infer --help").find(library), std::string::npos) << library;
    EXPECT_NE(LibrariesLoaded(FBM_BINARY, "joints --help").find(library), std::string::npos) << library;
  }
}

// Without fbm-full beside it, fbm still runs its own commands and says what is missing for the
// others (exit 1: an installation's fault, not the input's).
TEST(Cli, WithoutFbmFullTheOtherCommandsSaySo) {
  const std::filesystem::path dir = testing::TempPath("fbm_alone");
  std::filesystem::create_directories(dir);
  const std::filesystem::path alone = dir / "fbm";
  std::filesystem::copy_file(FBM_BINARY, alone, std::filesystem::copy_options::overwrite_existing);
  const std::string file = Generated("alone.c3d");
  auto run = [&](const std::string& args) { return testing::RunCommand(alone.string() + " " + args); };
  EXPECT_EQ(run("info " + file).exit_code, 0);
  const RunResult joints = run("joints --help");
  EXPECT_EQ(joints.exit_code, 1);
  EXPECT_NE(joints.out.find("fbm: internal error: cannot run " + (dir / "fbm-full").string()), std::string::npos) << joints.out;
  EXPECT_EQ(std::count(joints.out.begin(), joints.out.end(), '\n'), 1) << joints.out;
}

}  // namespace
}  // namespace fbm

namespace fbm {
namespace {

std::string ChainFile(const std::string& name) {
  const std::string path = testing::TempPath(name);
  WriteCapture(synth::GenerateRigidChain({.num_segments = 3, .amplitude_deg = 30, .noise_mm = 0.3, .seconds = 10}), path);
  return path;
}

TEST(CliInfer, PrintsGroupsAndThresholds) {
  const RunResult r = RunFbm("infer " + ChainFile("i.c3d") + " --method paper");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("threshold distance"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("G0   root"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("parent G1"), std::string::npos) << r.out;
}

// A C3D label in Latin-1 (as Windows acquisition software writes it) is read as UTF-8, so
// model.json can be written (it used to abort in the JSON writer).
TEST(CliInfer, Latin1LabelsReachModelJson) {
  Capture c = synth::GenerateRigidChain({.num_segments = 3, .amplitude_deg = 30, .noise_mm = 0.3, .seconds = 10});
  c.labels[0] = "\xC9paule";
  const std::string in = testing::TempPath("latin1_chain.c3d"), model = testing::TempPath("latin1_model.json");
  WriteCapture(c, in);
  const RunResult r = RunFbm("infer " + in + " -o " + model);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(ReadModelJson(model).markers[0], "\xC3\x89paule");
}

// auto is the command's default method; --s is the paper's and auto says it has none.
TEST(CliInfer, AutoIsTheDefaultMethod) {
  const std::string in = ChainFile("j.trc");
  const std::string model = testing::TempPath("default_method.json");
  const RunResult r = RunFbm("infer " + in + " -o " + model);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(ReadModelJson(model).method, "auto");
  EXPECT_EQ(r.out.find("belong to --method paper"), std::string::npos) << r.out;
  const RunResult with_s = RunFbm("infer " + in + " -o " + model + " --s 2");
  ASSERT_EQ(with_s.exit_code, 0) << with_s.out;
  EXPECT_NE(with_s.out.find("belong to --method paper; auto has no s"), std::string::npos) << with_s.out;
  ASSERT_EQ(RunFbm("infer " + in + " -o " + model + " --method paper").exit_code, 0);
  EXPECT_EQ(ReadModelJson(model).method, "paper");
}

TEST(CliInfer, WritesModelDotAndMatrices) {
  const std::string in = ChainFile("j.trc");
  const std::string model = testing::TempPath("model.json"), dot = testing::TempPath("tree.dot");
  const std::string prefix = testing::TempPath("m");
  const RunResult r = RunFbm("infer " + in + " -o " + model + " --dot " + dot + " --matrices " + prefix + " --s 1.5 --method paper");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const FbmModel m = ReadModelJson(model);
  EXPECT_EQ(m.groups.size(), 3u);
  EXPECT_EQ(m.distance_threshold.s, 1.5);
  EXPECT_EQ(m.up_axis, "y");  // the TRC default
  const auto d = ReadFileBytes(dot);
  EXPECT_EQ(std::string(d.begin(), d.end()).rfind("digraph fbm {", 0), 0u);
  const auto csv = ReadFileBytes(prefix + "_distance_range.csv");
  EXPECT_EQ(std::string(csv.begin(), csv.begin() + 10), ",S0M0,S0M1");
  EXPECT_TRUE(std::filesystem::exists(prefix + "_coherence_range.csv"));
}

TEST(CliInfer, BadInputAndOptionsExitWith2) {
  const std::string in = ChainFile("k.c3d");
  const RunResult up = RunFbm("infer " + in + " --up w");
  EXPECT_EQ(up.exit_code, 2);
  EXPECT_EQ(up.out, "fbm: error: --up: expected auto, floor, file, x, y or z, got 'w'\n");
  EXPECT_EQ(RunFbm("infer " + in + " --root NOPE").exit_code, 2);
  EXPECT_EQ(RunFbm("infer " + in + " --gmm magic").exit_code, 2);
  // A still capture.
  Capture still = synth::GenerateRigidChain({.num_segments = 2, .seconds = 5});
  for (int m = 0; m < still.NumMarkers(); ++m) {
    for (int f = 0; f < still.NumFrames(); ++f) still.points.SetPosition(m, f, still.points.Position(m, 0));
  }
  const std::string still_path = testing::TempPath("still.c3d");
  WriteCapture(still, still_path);
  const std::string model = testing::TempPath("never.json");
  const RunResult s = RunFbm("infer " + still_path + " -o " + model);
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_NE(s.out.find("static capture"), std::string::npos) << s.out;
  EXPECT_FALSE(std::filesystem::exists(model));
}

TEST(CliInfer, NeverSeenMarkersAreRefusedOrDropped) {
  Capture c = synth::GenerateRigidChain({.num_segments = 3, .amplitude_deg = 30, .noise_mm = 0.3, .seconds = 10});
  for (int f = 0; f < c.NumFrames(); ++f) c.points.SetMissing(4, f);
  const std::string path = testing::TempPath("unseen.c3d");
  WriteCapture(c, path);
  const RunResult refused = RunFbm("infer " + path + " --strict");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.out.find("'S1M1' is never seen"), std::string::npos) << refused.out;
  for (const char* method : {"paper", "auto"}) {
    const std::string model = testing::TempPath(std::string("unseen_") + method + ".json");
    const RunResult dropped = RunFbm("infer " + path + " --method " + std::string(method) + " -o " + model);
    EXPECT_EQ(dropped.exit_code, 0) << dropped.out;
    EXPECT_NE(dropped.out.find("1 markers are never seen and were dropped"), std::string::npos) << dropped.out;
    const FbmModel m = ReadModelJson(model);
    EXPECT_EQ(m.unseen, std::vector<std::string>{"S1M1"});
    EXPECT_EQ(m.method, method);
  }
  EXPECT_EQ(RunFbm("infer " + path + " --method fast").exit_code, 2);
}

TEST(CliDemo, RunsAndWritesItsFiles) {
  const std::string dir = testing::TempPath("demo");
  const RunResult r = RunFbm("demo -o " + dir + " --seconds 30");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  for (const char* f : {"human_rom.c3d", "human_rom.trc", "truth.json", "model.json", "joints.json", "tree.dot", "report.md"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  }
  // The 3-D page, unless the build has no three.js, which the demo then says.
  EXPECT_TRUE(std::filesystem::exists(dir + "/view.html") || r.out.find("this build has no three.js") != std::string::npos) << r.out;
  EXPECT_NE(ReadFileBytes(dir + "/report.md").size(), 0u);
  const auto report = ReadFileBytes(dir + "/report.md");
  EXPECT_NE(std::string(report.begin(), report.end()).find("3-D view"), std::string::npos);
  EXPECT_NE(r.out.find("partition        ARI"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rooted accuracy"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("links usable"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("methods side by side"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/model_paper.json"));
  // The demo's model is what `fbm infer` writes by default: auto's.
  EXPECT_EQ(ReadModelJson(dir + "/model.json").method, "auto");
  EXPECT_EQ(ReadModelJson(dir + "/model_paper.json").method, "paper");
}

TEST(CliSynth, SameSeedSameBytesAndScoresAgainstItsTruth) {
  const std::string a = testing::TempPath("sa"), b = testing::TempPath("sb");
  const std::string args = " --body chain --chain-segments 4 --motion rom --seconds 20 --noise 0.3 --seed 5";
  const RunResult ra = RunFbm("synth -o " + a + args), rb = RunFbm("synth -o " + b + args);
  ASSERT_EQ(ra.exit_code, 0) << ra.out;
  ASSERT_EQ(rb.exit_code, 0) << rb.out;
  EXPECT_EQ(ReadFileBytes(a + "/chain_rom.c3d"), ReadFileBytes(b + "/chain_rom.c3d"));
  EXPECT_EQ(ReadFileBytes(a + "/truth.json"), ReadFileBytes(b + "/truth.json"));
  const std::string model = testing::TempPath("chain_model.json");
  ASSERT_EQ(RunFbm("infer " + a + "/chain_rom.c3d -o " + model).exit_code, 0);
  const RunResult score = RunFbm("score " + model + " " + a + "/truth.json --json");
  ASSERT_EQ(score.exit_code, 0) << score.out;
  const auto j = nlohmann::json::parse(score.out);
  EXPECT_EQ(j["markers_scored"], 12);
  EXPECT_TRUE(j.contains("adjusted_rand_index"));
  EXPECT_EQ(RunFbm("score " + model + " " + model).exit_code, 2);  // not a truth file
  EXPECT_EQ(RunFbm("synth -o " + a + " --motion dance").exit_code, 2);
  EXPECT_EQ(RunFbm("synth -o " + a + " --body octopus").exit_code, 2);
}

TEST(CliGmm, FitsOneColumn) {
  std::string csv = "name,value\n";
  for (int i = 0; i < 300; ++i) {
    const double v = (i % 2 ? 3.0 : 40.0) + 0.01 * ((i * 37) % 101 - 50);
    csv += "x," + std::to_string(v) + "\n";
  }
  csv += "y,\n";  // an empty cell is skipped
  const std::string path = testing::TempPath("values.csv");
  WriteFileAtomically(path, csv);
  for (const char* gmm : {"fj", "bic"}) {
    const RunResult r = RunFbm("gmm " + path + " --column 2 --json --gmm " + std::string(gmm));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["values"], 300) << gmm;
    EXPECT_EQ(j["components"].size(), 2u) << gmm;
    EXPECT_NEAR(j["mu1"].get<double>(), 3.0, 0.05) << gmm;
    EXPECT_GT(j["o"].get<double>(), 3.2) << gmm;
    EXPECT_LT(j["o"].get<double>(), 39.8) << gmm;
  }
  const RunResult text = RunFbm("gmm " + path + " --column 2 --gmm fj");
  EXPECT_NE(text.out.find("message length path"), std::string::npos) << text.out;
  EXPECT_EQ(RunFbm("gmm " + path + " --column 3").exit_code, 2);
  EXPECT_EQ(RunFbm("gmm " + path + " --column 1").exit_code, 2);  // names, not numbers
}

}  // namespace
}  // namespace fbm

namespace fbm {
namespace {

TEST(CliJoints, FitsTheJointsOfAnInferredChain) {
  const std::string in = testing::TempPath("jchain.c3d");
  WriteCapture(synth::GenerateRigidChain({.num_segments = 3, .amplitude_deg = 30, .noise_mm = 0.3, .seconds = 10}), in);
  const std::string model = testing::TempPath("jmodel.json"), out = testing::TempPath("joints.json");
  const std::string centres = testing::TempPath("jcentres.csv");
  ASSERT_EQ(RunFbm("infer " + in + " -o " + model).exit_code, 0);
  const RunResult table = RunFbm("joints " + in + " " + model);
  EXPECT_EQ(table.exit_code, 0) << table.out;
  EXPECT_NE(table.out.find("score"), std::string::npos) << table.out;
  const RunResult r = RunFbm("joints " + in + " " + model + " -o " + out + " --centres " + centres + " --relink");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto bytes = ReadFileBytes(out);
  const auto j = nlohmann::json::parse(std::string(bytes.begin(), bytes.end()));
  EXPECT_EQ(j["schema"], "fbm-joints");
  EXPECT_EQ(j["relinked"], true);
  ASSERT_EQ(j["joints"].size(), 2u);
  for (const auto& joint : j["joints"]) {
    EXPECT_EQ(joint["status"], "ok") << joint.dump();
    EXPECT_LT(joint["rms_gap_mm"].get<double>(), 2.0);
  }
  const auto csv = ReadFileBytes(centres);
  EXPECT_EQ(std::string(csv.begin(), csv.begin() + 16), "frame,time,G1_X,");
}

// Progress bars are for terminals: through a pipe, as here, infer and joints print only their
// results, however long they take.
TEST(CliProgress, QuietWithoutATerminal) {
  const std::string dir = testing::TempPath("progress_chain");
  ASSERT_EQ(RunFbm("synth -o " + dir + " --body chain --chain-segments 14 --chain-markers 4 --motion rom --seconds 30 --seed 3").exit_code, 0);
  const RunResult infer = RunFbm("infer " + dir + "/chain_rom.c3d -o " + dir + "/model.json");
  ASSERT_EQ(infer.exit_code, 0) << infer.out;
  EXPECT_EQ(infer.out, "wrote " + dir + "/model.json: 14 groups\n");
  const RunResult joints = RunFbm("joints " + dir + "/chain_rom.c3d " + dir + "/model.json -o " + dir + "/joints.json");
  ASSERT_EQ(joints.exit_code, 0) << joints.out;
  EXPECT_EQ(joints.out.find("pair fits"), std::string::npos) << joints.out;
  EXPECT_EQ(std::count(joints.out.begin(), joints.out.end(), '\n'), 1) << joints.out;
}

TEST(CliJoints, MismatchedOrBadInputExitsWith2AndWritesNothing) {
  const std::string in = testing::TempPath("jchain2.c3d"), other = testing::TempPath("jother.c3d");
  WriteCapture(synth::GenerateRigidChain({.num_segments = 3, .amplitude_deg = 30, .noise_mm = 0.3, .seconds = 10}), in);
  WriteCapture(testing::MakeRandomCapture({.num_markers = 4, .num_frames = 50, .seed = 41}), other);
  const std::string model = testing::TempPath("jmodel2.json"), out = testing::TempPath("never_joints.json");
  ASSERT_EQ(RunFbm("infer " + in + " -o " + model).exit_code, 0);
  const RunResult r = RunFbm("joints " + other + " " + model + " -o " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "fbm: error: " + other + ": no marker 'S0M0' of " + model + "\n");
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(RunFbm("joints " + in + " " + model + " --reference median").exit_code, 2);
  EXPECT_EQ(RunFbm("joints " + in + " " + in).exit_code, 2);  // not a model
}

// The mixture tolerances reach the fits and are recorded in model.json; a bad one exits 2.
TEST(CliInfer, MixtureTolerancesAreUsedAndRecorded) {
  const std::string c3d = testing::TempPath("tol.c3d");
  WriteCapture(testing::MakeRandomCapture({.num_markers = 12, .num_frames = 600, .seed = 45}), c3d);
  const std::string model = testing::TempPath("tol.json");
  ASSERT_EQ(RunFbm("infer " + c3d + " -o " + model + " --min-motion 0 --gmm-tolerance 1e-5 --fj-tolerance 1e-4").exit_code, 0);
  const auto j = nlohmann::json::parse(std::string(MappedFile(model).text()));
  EXPECT_EQ(j.at("options").at("em").at("tolerance").get<double>(), 1e-5);
  EXPECT_EQ(j.at("options").at("fj_tolerance").get<double>(), 1e-4);
  EXPECT_EQ(RunFbm("infer " + c3d + " --gmm-tolerance 0").exit_code, 2);
}

// Every --auto-* choice reaches the method and model.json (`--auto-parents tree` was once accepted
// and ignored).
TEST(CliInfer, AutoOptionsAreUsedAndRecorded) {
  const std::string c3d = testing::TempPath("autoopt.c3d");
  WriteCapture(testing::MakeRandomCapture({.num_markers = 12, .num_frames = 600, .seed = 46}), c3d);
  const std::string model = testing::TempPath("autoopt.json");
  ASSERT_EQ(RunFbm("infer " + c3d + " -o " + model +
                   " --min-motion 0 --method auto --auto-soft-tissue 3 --auto-frame-percentile 75 --auto-min-valid 0.5 --auto-computed 0")
                .exit_code,
            0);
  auto j = nlohmann::json::parse(std::string(MappedFile(model).text()));
  EXPECT_EQ(j.at("method").get<std::string>(), "auto");
  EXPECT_EQ(j.at("options").at("auto").at("soft_tissue_mm").get<double>(), 3.0);
  EXPECT_EQ(j.at("options").at("auto").at("frame_percentile").get<double>(), 75.0);
  EXPECT_EQ(j.at("options").at("auto").at("min_valid_fraction").get<double>(), 0.5);
  EXPECT_EQ(j.at("options").at("auto").at("computed_max_range_mm").get<double>(), 0.0);
  ASSERT_EQ(RunFbm("infer " + c3d + " -o " + model + " --min-motion 0 --method auto").exit_code, 0);
  j = nlohmann::json::parse(std::string(MappedFile(model).text()));
  EXPECT_EQ(j.at("options").at("auto").at("soft_tissue_mm").get<double>(), 8.0);
  EXPECT_EQ(j.at("options").at("auto").at("frame_percentile").get<double>(), 90.0);
  EXPECT_EQ(j.at("options").at("auto").at("axis_assignment").get<std::string>(), "best-fit");
  EXPECT_TRUE(j.contains("axis_markers"));
  EXPECT_EQ(RunFbm("infer " + c3d + " --method auto --auto-soft-tissue 0").exit_code, 2);
  EXPECT_EQ(RunFbm("infer " + c3d + " --method auto --auto-frame-percentile 150").exit_code, 2);
  EXPECT_EQ(RunFbm("infer " + c3d + " --method auto --auto-min-valid -1").exit_code, 2);
}

// The numpy peer (experiments/peers/numpy_fbm.py, Debian's numpy) computes R^E and R^c its own
// way (np.percentile, sorted rows with gaps): fbm's `--matrices` must agree on a chain with gaps
// across tile and block edges (37 markers, 9 000 frames: fbm seeds its tails from a sample).
double ReadMatrixCell(const std::vector<std::vector<std::string>>& rows, std::size_t r, std::size_t c) {
  return rows[r][c].empty() ? NAN : std::stod(rows[r][c]);
}

std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(std::string(MappedFile(path).text()));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

TEST(CliPeer, NumpyPeerComputesTheSameRanges) {
  if (std::system("/usr/bin/python3 -c 'import numpy' > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "Debian's python3-numpy is not installed (./fbm.sh test installs it)";
  }
  Capture cap = testing::MakeRandomCapture({.num_markers = 37, .num_frames = 9000, .gap_fraction = 0.05, .seed = 44});
  const std::string c3d = testing::TempPath("peer.c3d");
  WriteCapture(cap, c3d);
  const std::string ours = testing::TempPath("peer_fbm"), theirs = testing::TempPath("peer_numpy");
  ASSERT_EQ(RunFbm("infer " + c3d + " --matrices " + ours + " --min-motion 0").exit_code, 0);
  const std::string peer = std::string(FBM_SOURCE_DIR) + "/experiments/peers/numpy_fbm.py";
  ASSERT_EQ(std::system(("/usr/bin/python3 " + peer + " " + c3d + " --no-mixtures --matrices " + theirs + " > /dev/null").c_str()), 0);
  for (const char* name : {"_distance_range.csv", "_coherence_range.csv"}) {
    const auto a = ReadCsv(ours + name), b = ReadCsv(theirs + name);
    ASSERT_EQ(a.size(), 38u);
    ASSERT_EQ(b.size(), 38u);
    int compared = 0;
    for (std::size_t r = 1; r < a.size(); ++r) {
      for (std::size_t c = 1; c < a[r].size(); ++c) {
        const double x = ReadMatrixCell(a, r, c), y = ReadMatrixCell(b, r, c);
        ASSERT_EQ(std::isnan(x), std::isnan(y)) << name << " " << r << " " << c;
        if (std::isnan(x)) continue;
        EXPECT_NEAR(x, y, 1e-9 * (1 + std::abs(y))) << name << " " << r << " " << c;
        ++compared;
      }
    }
    EXPECT_GT(compared, 37 * 36);
  }
}

}  // namespace
}  // namespace fbm
