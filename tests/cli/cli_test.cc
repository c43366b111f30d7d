// The fbm command line as a user meets it: exit codes, one-line errors, no partial output.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

struct RunResult {
  int exit_code;
  std::string out;  // stdout and stderr
};

RunResult RunFbm(const std::string& args) {
  const std::string cmd = std::string(FBM_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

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

}  // namespace
}  // namespace fbm
