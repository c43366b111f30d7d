#include "fbm/core/units.h"

#include <algorithm>
#include <cctype>

#include "fbm/core/error.h"

namespace fbm {

double MillimetresPer(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMillimetre: return 1.0;
    case LengthUnit::kCentimetre: return 10.0;
    case LengthUnit::kMetre: return 1000.0;
    case LengthUnit::kInch: return 25.4;
  }
  FBM_CHECK(false);
}

std::string_view UnitName(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMillimetre: return "mm";
    case LengthUnit::kCentimetre: return "cm";
    case LengthUnit::kMetre: return "m";
    case LengthUnit::kInch: return "in";
  }
  FBM_CHECK(false);
}

std::optional<LengthUnit> ParseLengthUnit(std::string_view text) {
  std::string t;
  for (char c : text) {
    if (!std::isspace(static_cast<unsigned char>(c)) && c != '\0') {
      t.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    }
  }
  if (t == "mm" || t == "millimeter" || t == "millimeters" || t == "millimetre" ||
      t == "millimetres") {
    return LengthUnit::kMillimetre;
  }
  if (t == "cm" || t == "centimeter" || t == "centimeters" || t == "centimetre" ||
      t == "centimetres") {
    return LengthUnit::kCentimetre;
  }
  if (t == "m" || t == "meter" || t == "meters" || t == "metre" || t == "metres") {
    return LengthUnit::kMetre;
  }
  if (t == "in" || t == "inch" || t == "inches") return LengthUnit::kInch;
  return std::nullopt;
}

}  // namespace fbm
