#pragma once
// The C3D parameter section as data: groups of typed, multi-dimensional parameters. Readers fill
// it with every group and parameter of a file (numbers converted to the host's little-endian
// IEEE form, whatever the file's processor), and the C3D writer writes back the ones fbm does not
// own, so that unknown groups survive a read-write round trip.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fbm {

// The C3D type codes: the value is the byte size, negative for characters.
enum class ParameterType : std::int8_t { kChar = -1, kByte = 1, kInt16 = 2, kFloat = 4 };

struct Parameter {
  std::string name;  // as in the file (upper case by convention)
  std::string description;
  bool locked = false;
  ParameterType type = ParameterType::kInt16;
  std::vector<int> dimensions;  // empty for a scalar
  // NumElements() * |type| bytes; int16 and float in host (little-endian IEEE) order.
  std::vector<std::uint8_t> data;

  std::size_t NumElements() const;
  // Element i as a number, whatever the stored type (chars give their byte value).
  double AsDouble(std::size_t i) const;
  // Element i of an int16 parameter read as unsigned (C3D counts above 32767).
  std::uint16_t AsUint16(std::size_t i) const;
  // A character parameter as strings: dimensions[0] characters each, trailing blanks trimmed.
  std::vector<std::string> AsStrings() const;

  static Parameter Int16s(std::string name, const std::vector<int>& values, bool as_scalar = false);
  static Parameter Floats(std::string name, const std::vector<float>& values, bool as_scalar = false);
  static Parameter Strings(std::string name, const std::vector<std::string>& values);
};

struct ParameterGroup {
  int id = 0;  // positive; parameters refer to their group by it
  std::string name;
  std::string description;
  bool locked = false;
  std::vector<Parameter> parameters;

  const Parameter* Find(std::string_view name) const;
  Parameter* Find(std::string_view name);
  // Replaces a parameter of the same name, or appends.
  void Set(Parameter parameter);
  void Erase(std::string_view name);
};

struct ParameterSet {
  std::vector<ParameterGroup> groups;

  const ParameterGroup* FindGroup(std::string_view name) const;
  ParameterGroup* FindGroup(std::string_view name);
  // Finds or creates a group (with the next free id).
  ParameterGroup& Group(std::string_view name);
  const Parameter* Find(std::string_view group, std::string_view name) const;
};

}  // namespace fbm
