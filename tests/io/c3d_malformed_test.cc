// Malformed C3D input: every case ends in a clear fbm::Error naming the file (or, where the
// reader can repair the damage, a capture with a warning), never a crash, a hang or an allocation
// larger than the file justifies. Run under FBM_SANITIZE=address;undefined as well.
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "fbm/io/c3d_reader.h"
#include "fbm/io/c3d_writer.h"
#include "fbm/io/file.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes Generated() {
  const Capture cap = testing::MakeRandomCapture({.num_markers = 8, .num_frames = 200, .seed = 11});
  const std::string s = EncodeC3d(cap);
  return Bytes(s.begin(), s.end());
}

std::string ErrorOf(const Bytes& b) {
  try {
    ParseC3d(b, "bad.c3d");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(C3dMalformed, EmptyFile) { EXPECT_EQ(ErrorOf({}), "bad.c3d: empty file"); }

TEST(C3dMalformed, NotC3dAtAll) {
  const std::string text(2000, 'x');
  const std::string e = ErrorOf(Bytes(text.begin(), text.end()));
  EXPECT_NE(e.find("not a C3D file"), std::string::npos) << e;
  EXPECT_EQ(e.rfind("bad.c3d: ", 0), 0u);
  EXPECT_NE(ErrorOf(Bytes(100, 0x50)).find("not a C3D file"), std::string::npos);
}

TEST(C3dMalformed, UnknownProcessor) {
  Bytes b = Generated();
  b[512 + 3] = 99;
  EXPECT_NE(ErrorOf(b).find("unknown processor type 99"), std::string::npos);
}

void ExpectTruncationsFail(const Bytes& full, const std::string& what) {
  const std::size_t data_end = full.size();
  for (std::size_t cut = 512; cut < full.size(); cut += 512) {
    Bytes b(full.begin(), full.begin() + static_cast<long>(cut));
    std::string e;
    try {
      const Capture c = ParseC3d(b, "bad.c3d");
      // A cut after the last data byte (only padding lost) may load; it must then be complete.
      const Capture whole = ParseC3d(full, "whole.c3d");
      EXPECT_EQ(c.NumFrames(), whole.NumFrames()) << what << " cut at " << cut << " of " << data_end;
      EXPECT_EQ(c.points.NumValidSamples(), whole.points.NumValidSamples());
      continue;
    } catch (const Error& err) {
      e = err.what();
    }
    EXPECT_EQ(e.rfind("bad.c3d: ", 0), 0u) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

TEST(C3dMalformed, GeneratedFileTruncatedAtEveryBlock) { ExpectTruncationsFail(Generated(), "generated"); }

TEST(C3dMalformed, RealFilesTruncatedAtEveryBlock) {
  for (const char* f : {"c3d-org-samples/sample_01/Eb015pi.c3d", "c3d-org-samples/sample_01/Eb015vr.c3d",
                        "c3d-org-samples/sample_02/sgi_real.c3d", "btkdata/mocap36.c3d",
                        "ezc3d-testfiles/Vicon.c3d"}) {
    const std::string path = testing::RealFile(f);
    FBM_REQUIRE_REAL_FILE(path);
    ExpectTruncationsFail(ReadFileBytes(path), f);
  }
}

TEST(C3dMalformed, TruncatedDataSaysSo) {
  Bytes b = Generated();
  b.resize(b.size() - 1024);
  const std::string e = ErrorOf(b);
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
}

// Offset of the first entry's next-pointer (after the 4-byte header, 2 bytes, and the name).
std::size_t FirstPointer(const Bytes& b) { return 512 + 4 + 2 + static_cast<std::size_t>(std::abs(static_cast<std::int8_t>(b[516]))); }

TEST(C3dMalformed, PointerPastTheEndIsRepairedOrRefused) {
  Bytes b = Generated();
  const std::size_t at = FirstPointer(b);
  b[at] = 0xF0;
  b[at + 1] = 0x7F;
  // The group's own size leads to the next entry, so the reader repairs it and says so.
  const Capture c = ParseC3d(b, "bad.c3d");
  bool warned = false;
  for (const auto& w : c.source.warnings) warned |= w.find("pointer") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_EQ(c.NumMarkers(), 8);
  // With the group description length garbled too, nothing leads anywhere: refused.
  b[at + 2] = 0xFF;
  const std::string e = ErrorOf(b);
  EXPECT_NE(e.find("corrupted parameter section"), std::string::npos) << e;
}

TEST(C3dMalformed, PointerBackwardsDoesNotLoop) {
  Bytes b = Generated();
  const std::size_t at = FirstPointer(b);
  const auto back = static_cast<std::uint16_t>(-8);  // leads before the entry itself
  b[at] = back & 0xFF;
  b[at + 1] = back >> 8;
  b[at + 2] = 0xFF;
  const std::string e = ErrorOf(b);
  EXPECT_NE(e.find("corrupted parameter section"), std::string::npos) << e;
}

TEST(C3dMalformed, AbsurdPointCountIsCheckedAgainstTheFileSize) {
  Bytes b = Generated();
  b[2] = 0xFF;  // word 2: 65535 points
  b[3] = 0xFF;
  const std::string e = ErrorOf(b);
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
}

// A three-block C3D whose parameter section holds the group POINT and then `param` (name length,
// group id, name, next-entry offset, type, dimensions...).
Bytes FileWithOneParameter(const std::vector<std::uint8_t>& param) {
  Bytes b(3 * 512, 0);
  b[0] = 2;
  b[1] = 0x50;
  b[512 + 1] = 0x50;
  b[512 + 2] = 1;
  b[512 + 3] = 84;
  std::size_t p = 516;
  const std::uint8_t group[] = {5, 0xFF, 'P', 'O', 'I', 'N', 'T', 3, 0, 0};
  std::memcpy(&b[p], group, sizeof group);
  p += sizeof group;
  std::memcpy(&b[p], param.data(), param.size());
  return b;
}

TEST(C3dMalformed, AbsurdParameterDimensionsAreRefused) {
  // A parameter of 255 x 255 x 255 floats in a file of a few kB.
  const std::string e = ErrorOf(FileWithOneParameter({4, 1, 'H', 'U', 'G', 'E', 0, 0, 4, 3, 255, 255, 255}));
  EXPECT_NE(e.find("claims"), std::string::npos) << e;
}

TEST(C3dMalformed, ParameterElementCountsThatWouldWrapAreRefused) {
  // Found by fuzz_c3d: 9 dimensions of 128 int16 are 2^63 elements of 2 bytes, 2^64 bytes, which
  // wrapped to 0 in the byte count, so the copy loop ran past an empty buffer.
  const std::string e =
      ErrorOf(FileWithOneParameter({4, 1, 'W', 'R', 'A', 'P', 0, 0, 2, 9, 128, 128, 128, 128, 128, 128, 128, 128, 128}));
  EXPECT_NE(e.find("parameter 'WRAP' claims"), std::string::npos) << e;
}

TEST(C3dMalformed, RandomCorruptionNeverCrashes) {
  const Bytes good = Generated();
  std::mt19937_64 rng(2024);
  std::uniform_int_distribution<std::size_t> where(0, 3 * 512);  // header and parameters
  std::uniform_int_distribution<int> value(0, 255), count(1, 8);
  int loaded = 0, refused = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Bytes b = good;
    for (int k = count(rng); k > 0; --k) b[std::min(where(rng), b.size() - 1)] = static_cast<std::uint8_t>(value(rng));
    try {
      const Capture c = ParseC3d(b, "fuzz.c3d");
      ++loaded;
      EXPECT_LE(static_cast<std::size_t>(c.NumMarkers()) * c.NumFrames() * 8, b.size() * 4);
    } catch (const Error& e) {
      ++refused;
      EXPECT_EQ(std::string(e.what()).rfind("fuzz.c3d: ", 0), 0u);
    }
  }
  EXPECT_EQ(loaded + refused, 3000);
  EXPECT_GT(refused, 0);
}

}  // namespace
}  // namespace fbm
