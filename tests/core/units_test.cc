#include "fbm/core/units.h"

#include <gtest/gtest.h>

namespace fbm {
namespace {

TEST(Units, ParsesTheSpellingsFilesUse) {
  EXPECT_EQ(ParseLengthUnit("mm"), LengthUnit::kMillimetre);
  EXPECT_EQ(ParseLengthUnit(" MM "), LengthUnit::kMillimetre);
  EXPECT_EQ(ParseLengthUnit("m"), LengthUnit::kMetre);
  EXPECT_EQ(ParseLengthUnit("Meters"), LengthUnit::kMetre);
  EXPECT_EQ(ParseLengthUnit("cm"), LengthUnit::kCentimetre);
  EXPECT_EQ(ParseLengthUnit("in"), LengthUnit::kInch);
  EXPECT_FALSE(ParseLengthUnit("furlong").has_value());
  EXPECT_FALSE(ParseLengthUnit("").has_value());
}

TEST(Units, ConvertToMillimetres) {
  EXPECT_EQ(MillimetresPer(LengthUnit::kMetre), 1000.0);
  EXPECT_EQ(MillimetresPer(LengthUnit::kCentimetre), 10.0);
  EXPECT_EQ(MillimetresPer(LengthUnit::kInch), 25.4);
  EXPECT_EQ(UnitName(LengthUnit::kMillimetre), "mm");
}

}  // namespace
}  // namespace fbm
