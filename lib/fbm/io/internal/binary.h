#pragma once
// Numbers as the three C3D processor types store them.
//  Intel (84): little-endian int16, IEEE-754 float.
//  DEC   (85): little-endian int16, VAX F-float (16-bit halves swapped, exponent bias 129).
//  SGI   (86): big-endian int16 and IEEE-754 float (MIPS).

#include <bit>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace fbm::internal {

enum class Processor : std::uint8_t { kIntel = 84, kDec = 85, kSgi = 86 };

std::string_view ProcessorName(Processor p);

// A VAX F-float read from 4 bytes as stored in a DEC file: swap the 16-bit halves, read as
// IEEE little-endian, divide by 4 (VAX has bias 128 and a 0.1f mantissa, IEEE bias 127 and 1.f).
float DecodeVaxFloat(const std::uint8_t* bytes);

// A float as processor P stores it, for loops that choose P once (Decoder::Float chooses per call).
template <Processor P>
inline float DecodeFloat(const std::uint8_t* b) {
  if constexpr (P == Processor::kIntel) {
    float f;
    std::memcpy(&f, b, 4);
    return f;
  } else if constexpr (P == Processor::kDec) {
    return DecodeVaxFloat(b);
  } else {
    return std::bit_cast<float>((std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (std::uint32_t{b[2]} << 8) |
                                std::uint32_t{b[3]});
  }
}

class Decoder {
 public:
  explicit Decoder(Processor processor) : processor_(processor) {}
  Processor processor() const { return processor_; }
  std::int16_t Int16(const std::uint8_t* bytes) const {
    return static_cast<std::int16_t>(Uint16(bytes));
  }
  std::uint16_t Uint16(const std::uint8_t* bytes) const {
    if (processor_ == Processor::kSgi) {
      return static_cast<std::uint16_t>((bytes[0] << 8) | bytes[1]);
    }
    return static_cast<std::uint16_t>(bytes[0] | (bytes[1] << 8));
  }
  float Float(const std::uint8_t* bytes) const;

 private:
  Processor processor_;
};

// Little-endian (Intel) encoding, the only form fbm writes.
void PutUint16(std::uint8_t* out, std::uint16_t v);
void PutFloat(std::uint8_t* out, float v);

}  // namespace fbm::internal
