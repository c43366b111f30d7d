#include "fbm/core/parameter_set.h"

#include <algorithm>
#include <cstring>

#include "fbm/core/error.h"

namespace fbm {
namespace {

bool SameName(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::toupper(static_cast<unsigned char>(x)) ==
                  std::toupper(static_cast<unsigned char>(y));
         });
}

std::string TrimRight(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0' || s.back() == '\t')) s.pop_back();
  return s;
}

}  // namespace

std::size_t Parameter::NumElements() const {
  std::size_t n = 1;
  for (int d : dimensions) n *= static_cast<std::size_t>(d);
  return n;
}

double Parameter::AsDouble(std::size_t i) const {
  switch (type) {
    case ParameterType::kChar:
    case ParameterType::kByte:
      FBM_CHECK(i < data.size());
      return data[i];
    case ParameterType::kInt16: {
      FBM_CHECK(2 * i + 2 <= data.size());
      std::int16_t v;
      std::memcpy(&v, &data[2 * i], 2);
      return v;
    }
    case ParameterType::kFloat: {
      FBM_CHECK(4 * i + 4 <= data.size());
      float v;
      std::memcpy(&v, &data[4 * i], 4);
      return v;
    }
  }
  FBM_CHECK(false);
}

std::uint16_t Parameter::AsUint16(std::size_t i) const {
  if (type == ParameterType::kInt16) {
    FBM_CHECK(2 * i + 2 <= data.size());
    std::uint16_t v;
    std::memcpy(&v, &data[2 * i], 2);
    return v;
  }
  const double d = AsDouble(i);
  return d < 0 ? 0 : d > 65535 ? 65535 : static_cast<std::uint16_t>(d);
}

std::vector<std::string> Parameter::AsStrings() const {
  std::vector<std::string> out;
  if (type != ParameterType::kChar) return out;
  if (dimensions.empty()) {
    out.push_back(TrimRight(std::string(data.begin(), data.end())));
    return out;
  }
  const std::size_t len = static_cast<std::size_t>(dimensions[0]);
  if (len == 0) return out;
  const std::size_t count = data.size() / len;
  for (std::size_t k = 0; k < count; ++k) {
    out.push_back(TrimRight(std::string(reinterpret_cast<const char*>(&data[k * len]), len)));
  }
  return out;
}

Parameter Parameter::Int16s(std::string name, const std::vector<int>& values, bool as_scalar) {
  Parameter p;
  p.name = std::move(name);
  p.type = ParameterType::kInt16;
  if (!(as_scalar && values.size() == 1)) p.dimensions = {static_cast<int>(values.size())};
  p.data.resize(2 * values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto v = static_cast<std::uint16_t>(values[i] & 0xFFFF);
    std::memcpy(&p.data[2 * i], &v, 2);
  }
  return p;
}

Parameter Parameter::Floats(std::string name, const std::vector<float>& values, bool as_scalar) {
  Parameter p;
  p.name = std::move(name);
  p.type = ParameterType::kFloat;
  if (!(as_scalar && values.size() == 1)) p.dimensions = {static_cast<int>(values.size())};
  p.data.resize(4 * values.size());
  if (!values.empty()) std::memcpy(p.data.data(), values.data(), 4 * values.size());
  return p;
}

Parameter Parameter::Strings(std::string name, const std::vector<std::string>& values) {
  Parameter p;
  p.name = std::move(name);
  p.type = ParameterType::kChar;
  std::size_t len = 1;
  for (const auto& s : values) len = std::max(len, s.size());
  p.dimensions = {static_cast<int>(len), static_cast<int>(values.size())};
  p.data.assign(len * values.size(), ' ');
  for (std::size_t k = 0; k < values.size(); ++k) {
    std::copy(values[k].begin(), values[k].end(), p.data.begin() + static_cast<long>(k * len));
  }
  return p;
}

const Parameter* ParameterGroup::Find(std::string_view n) const {
  for (const auto& p : parameters) {
    if (SameName(p.name, n)) return &p;
  }
  return nullptr;
}

Parameter* ParameterGroup::Find(std::string_view n) {
  for (auto& p : parameters) {
    if (SameName(p.name, n)) return &p;
  }
  return nullptr;
}

void ParameterGroup::Set(Parameter parameter) {
  if (Parameter* existing = Find(parameter.name)) {
    if (parameter.description.empty()) parameter.description = existing->description;
    *existing = std::move(parameter);
  } else {
    parameters.push_back(std::move(parameter));
  }
}

void ParameterGroup::Erase(std::string_view n) {
  std::erase_if(parameters, [&](const Parameter& p) { return SameName(p.name, n); });
}

const ParameterGroup* ParameterSet::FindGroup(std::string_view n) const {
  for (const auto& g : groups) {
    if (SameName(g.name, n)) return &g;
  }
  return nullptr;
}

ParameterGroup* ParameterSet::FindGroup(std::string_view n) {
  for (auto& g : groups) {
    if (SameName(g.name, n)) return &g;
  }
  return nullptr;
}

ParameterGroup& ParameterSet::Group(std::string_view n) {
  if (ParameterGroup* g = FindGroup(n)) return *g;
  int id = 1;
  for (const auto& g : groups) id = std::max(id, g.id + 1);
  groups.push_back(ParameterGroup{id, std::string(n), "", false, {}});
  return groups.back();
}

const Parameter* ParameterSet::Find(std::string_view group, std::string_view name) const {
  const ParameterGroup* g = FindGroup(group);
  return g ? g->Find(name) : nullptr;
}

}  // namespace fbm
