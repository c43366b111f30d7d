#include "fbm/core/parameter_set.h"

#include <gtest/gtest.h>

namespace fbm {
namespace {

TEST(Parameter, StringsAreTrimmedAndSplitByFirstDimension) {
  const Parameter p = Parameter::Strings("LABELS", {"RASI", "LONGER_LABEL", ""});
  ASSERT_EQ(p.dimensions.size(), 2u);
  EXPECT_EQ(p.dimensions[0], 12);
  EXPECT_EQ(p.dimensions[1], 3);
  const auto s = p.AsStrings();
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0], "RASI");
  EXPECT_EQ(s[1], "LONGER_LABEL");
  EXPECT_EQ(s[2], "");
}

TEST(Parameter, Int16ReadsUnsignedAboveInt16Max) {
  const Parameter p = Parameter::Int16s("FRAMES", {40000}, true);
  EXPECT_TRUE(p.dimensions.empty());
  EXPECT_EQ(p.NumElements(), 1u);
  EXPECT_EQ(p.AsUint16(0), 40000);
  EXPECT_EQ(p.AsDouble(0), 40000 - 65536);  // the signed view
}

TEST(Parameter, FloatsKeepTheirValues) {
  const Parameter p = Parameter::Floats("SCALE", {-0.1f, 2.5f});
  EXPECT_EQ(p.NumElements(), 2u);
  EXPECT_FLOAT_EQ(static_cast<float>(p.AsDouble(0)), -0.1f);
  EXPECT_EQ(p.AsDouble(1), 2.5);
  EXPECT_EQ(p.AsUint16(1), 2);
}

TEST(ParameterSet, FindIsCaseInsensitiveAndGroupCreatesOnce) {
  ParameterSet set;
  set.Group("POINT").Set(Parameter::Int16s("USED", {3}, true));
  set.Group("point").Set(Parameter::Int16s("USED", {4}, true));
  ASSERT_EQ(set.groups.size(), 1u);
  ASSERT_NE(set.Find("Point", "used"), nullptr);
  EXPECT_EQ(set.Find("POINT", "USED")->AsUint16(0), 4);
  EXPECT_EQ(set.Find("POINT", "NOPE"), nullptr);
  set.Group("ANALOG");
  EXPECT_EQ(set.FindGroup("ANALOG")->id, 2);
  set.FindGroup("POINT")->Erase("USED");
  EXPECT_EQ(set.Find("POINT", "USED"), nullptr);
}

}  // namespace
}  // namespace fbm
