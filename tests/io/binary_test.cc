#include "fbm/io/internal/binary.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

namespace fbm::internal {
namespace {

// An independent VAX F-float encoder from the definition: value = 0.1f x 2^(E - 128), with the
// sign/exponent half stored first, each 16-bit half little-endian.
void EncodeVax(float v, std::uint8_t out[4]) {
  std::uint32_t bits = 0;
  if (v != 0.0f) {
    int e = 0;
    const double m = std::frexp(std::abs(static_cast<double>(v)), &e);  // m in [0.5, 1)
    const auto frac = static_cast<std::uint32_t>(std::llround((m * 2.0 - 1.0) * (1 << 23)));
    bits = (v < 0 ? 0x80000000u : 0u) | (static_cast<std::uint32_t>(e + 128) << 23) | frac;
  }
  const std::uint16_t hi = bits >> 16, lo = bits & 0xFFFF;
  out[0] = hi & 0xFF;
  out[1] = hi >> 8;
  out[2] = lo & 0xFF;
  out[3] = lo >> 8;
}

TEST(Binary, VaxFloatOfOneFromTheSpecification) {
  const std::uint8_t one[4] = {0x80, 0x40, 0x00, 0x00};
  EXPECT_EQ(DecodeVaxFloat(one), 1.0f);
  const std::uint8_t zero[4] = {0, 0, 0, 0};
  EXPECT_EQ(DecodeVaxFloat(zero), 0.0f);
}

TEST(Binary, VaxFloatAgreesWithIndependentEncoder) {
  for (float v : {1.0f, -1.0f, 0.5f, 248.583f, -0.0833333f, 1e-20f, 3.0e30f, 15888.0f, -12345.678f}) {
    std::uint8_t b[4];
    EncodeVax(v, b);
    EXPECT_EQ(DecodeVaxFloat(b), v) << v;
  }
}

TEST(Binary, SgiIsBigEndian) {
  const Decoder sgi(Processor::kSgi);
  const std::uint8_t one[4] = {0x3F, 0x80, 0x00, 0x00};
  EXPECT_EQ(sgi.Float(one), 1.0f);
  const std::uint8_t w[2] = {0x01, 0x02};
  EXPECT_EQ(sgi.Uint16(w), 0x0102);
  EXPECT_EQ(Decoder(Processor::kIntel).Uint16(w), 0x0201);
  EXPECT_EQ(Decoder(Processor::kDec).Uint16(w), 0x0201);
  const std::uint8_t minus_one[2] = {0xFF, 0xFF};
  EXPECT_EQ(sgi.Int16(minus_one), -1);
}

TEST(Binary, IntelRoundTrip) {
  std::uint8_t b[4];
  PutFloat(b, -3.25f);
  EXPECT_EQ(Decoder(Processor::kIntel).Float(b), -3.25f);
  PutUint16(b, 0xBEEF);
  EXPECT_EQ(Decoder(Processor::kIntel).Uint16(b), 0xBEEF);
}

}  // namespace
}  // namespace fbm::internal
