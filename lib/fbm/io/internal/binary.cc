#include "fbm/io/internal/binary.h"

#include <bit>
#include <cstring>

static_assert(std::endian::native == std::endian::little, "fbm assumes a little-endian host");

namespace fbm::internal {

std::string_view ProcessorName(Processor p) {
  switch (p) {
    case Processor::kIntel: return "intel";
    case Processor::kDec: return "dec";
    case Processor::kSgi: return "sgi";
  }
  return "unknown";
}

float DecodeVaxFloat(const std::uint8_t* b) {
  const std::uint8_t swapped[4] = {b[2], b[3], b[0], b[1]};
  std::uint32_t bits;
  std::memcpy(&bits, swapped, 4);
  if (((bits >> 23) & 0xFF) == 0) return 0.0f;  // VAX: exponent 0 is zero (or reserved)
  float f;
  std::memcpy(&f, &bits, 4);
  return f / 4.0f;
}

float Decoder::Float(const std::uint8_t* b) const {
  switch (processor_) {
    case Processor::kIntel: return DecodeFloat<Processor::kIntel>(b);
    case Processor::kDec: return DecodeFloat<Processor::kDec>(b);
    case Processor::kSgi: return DecodeFloat<Processor::kSgi>(b);
  }
  return 0.0f;
}

void PutUint16(std::uint8_t* out, std::uint16_t v) {
  out[0] = static_cast<std::uint8_t>(v & 0xFF);
  out[1] = static_cast<std::uint8_t>(v >> 8);
}

void PutFloat(std::uint8_t* out, float v) { std::memcpy(out, &v, 4); }

}  // namespace fbm::internal
