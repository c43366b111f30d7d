#include "fbm/io/file.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "fbm/io/capture_io.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

TEST(File, AtomicWriteReplacesAndLeavesNoTemporary) {
  const std::string path = testing::TempPath("atomic.txt");
  WriteFileAtomically(path, "first");
  WriteFileAtomically(path, "second");
  const auto b = ReadFileBytes(path);
  EXPECT_EQ(std::string(b.begin(), b.end()), "second");
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(path).parent_path())) {
    EXPECT_EQ(e.path().string().find(path + ".tmp"), std::string::npos);
  }
}

TEST(File, WriteIntoMissingFolderFailsCleanly) {
  const std::string path = testing::TempPath("no/such/dir/out.c3d");
  try {
    WriteFileAtomically(path, "x");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot write", 0), 0u) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(File, MissingFileIsAnError) {
  try {
    ReadCapture("/nonexistent/file.c3d");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/file.c3d: cannot open: No such file or directory");
  }
}

TEST(File, ExtensionIsLowerCase) {
  EXPECT_EQ(FileExtension("a/b.C3D"), "c3d");
  EXPECT_EQ(FileExtension("noext"), "");
  EXPECT_EQ(FormatFromExtension("x.TRC"), FileFormat::kTrc);
  EXPECT_FALSE(FormatFromExtension("x.mat").has_value());
}

TEST(CaptureIo, WritesEachFormatAndReadsItBack) {
  const Capture cap = testing::MakeRandomCapture({.num_markers = 3, .num_frames = 40, .seed = 31});
  for (const char* ext : {"c3d", "trc"}) {
    const std::string path = testing::TempPath(std::string("rt.") + ext);
    WriteCapture(cap, path);
    const Capture back = ReadCapture(path);
    EXPECT_EQ(back.labels, cap.labels) << ext;
    EXPECT_EQ(back.points.NumValidSamples(), cap.points.NumValidSamples()) << ext;
  }
  EXPECT_THROW(WriteCapture(cap, testing::TempPath("x.xyz")), Error);
}

TEST(CaptureIo, UnknownContentIsRefused) {
  const std::string path = testing::TempPath("junk.dat");
  WriteFileAtomically(path, "just some text\n");
  EXPECT_THROW(ReadCapture(path), Error);
}

}  // namespace
}  // namespace fbm
