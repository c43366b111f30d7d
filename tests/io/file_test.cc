#include "fbm/io/file.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "fbm/io/c3d_writer.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/trc.h"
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

// Pieces go to a temporary file beside the output; only Commit() puts them at the path, and a
// writer abandoned before it (an exception on the way) leaves the earlier file as it was.
TEST(File, AtomicWriterCommitsItsPiecesOrLeavesNothing) {
  const std::string path = testing::TempPath("atomic_pieces.txt");
  WriteFileAtomically(path, "earlier");
  try {
    AtomicFileWriter out(path);
    out.Write("half ");
    throw Error("stopped");
  } catch (const Error&) {
  }
  auto b = ReadFileBytes(path);
  EXPECT_EQ(std::string(b.begin(), b.end()), "earlier");
  {
    AtomicFileWriter out(path);
    out.Write("one, ");
    out.Write("");
    out.Write("two");
    b = ReadFileBytes(path);
    EXPECT_EQ(std::string(b.begin(), b.end()), "earlier");  // not before Commit()
    out.Commit();
  }
  b = ReadFileBytes(path);
  EXPECT_EQ(std::string(b.begin(), b.end()), "one, two");
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(path).parent_path())) {
    EXPECT_EQ(e.path().string().find(path + ".tmp"), std::string::npos);
  }
  try {
    AtomicFileWriter out(testing::TempPath("no/such/dir/pieces.txt"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pieces.txt: cannot write"), std::string::npos) << e.what();
  }
}

// C3D and TRC are written piece by piece (about 1 MiB at a time): the file is byte for byte what
// the whole-file encoders give, across several pieces.
TEST(CaptureIo, StreamedFilesAreTheWholeFileEncodings) {
  Capture cap = testing::MakeRandomCapture({.num_markers = 7, .num_frames = 20011, .gap_fraction = 0.1, .seed = 32});
  const std::string c3d = testing::TempPath("streamed.c3d"), trc = testing::TempPath("streamed.trc");
  WriteCapture(cap, c3d);
  WriteCapture(cap, trc);
  const auto c = ReadFileBytes(c3d), t = ReadFileBytes(trc);
  const std::string whole_c3d = EncodeC3d(cap), whole_trc = EncodeTrc(cap, std::filesystem::path(trc).filename().string());
  ASSERT_GT(whole_c3d.size(), 2u << 20);  // more than two pieces of each
  ASSERT_GT(whole_trc.size(), 2u << 20);
  EXPECT_TRUE(std::string(c.begin(), c.end()) == whole_c3d);
  EXPECT_TRUE(std::string(t.begin(), t.end()) == whole_trc);
  EXPECT_EQ(whole_c3d.size() % 512, 0u);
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
