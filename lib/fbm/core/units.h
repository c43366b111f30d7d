#pragma once
// Length units of motion-capture files. fbm stores every coordinate in millimetres and records
// the unit the file used, so that a writer can say what was read.

#include <optional>
#include <string>
#include <string_view>

namespace fbm {

enum class LengthUnit { kMillimetre, kCentimetre, kMetre, kInch };

// Millimetres per one `unit`.
double MillimetresPer(LengthUnit unit);

// The canonical short name: "mm", "cm", "m", "in".
std::string_view UnitName(LengthUnit unit);

// Parses a unit name as files spell it ("mm", "MM", " mm ", "millimeters", "m", "cm", "in").
// Returns nullopt for anything else (the caller decides whether that is an error).
std::optional<LengthUnit> ParseLengthUnit(std::string_view text);

}  // namespace fbm
