#include "fbm/io/internal/text.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>

#include "fbm/core/capture.h"
#include "fbm/core/error.h"

namespace fbm::internal {
namespace {
bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\0'; }
}  // namespace

void FailFile(const std::string& name, const std::string& what) { throw Error(name + ": " + what); }

std::string Trim(std::string_view s) {
  std::size_t a = 0, e = s.size();
  while (a < e && IsBlank(s[a])) ++a;
  while (e > a && IsBlank(s[e - 1])) --e;
  return std::string(s.substr(a, e - a));
}

std::string StripSubjectPrefix(const std::string& label) {
  const auto colon = label.find(':');
  if (colon == std::string::npos || colon + 1 >= label.size()) return label;
  return label.substr(colon + 1);
}

void StoreTextSample(Capture* cap, int marker, int frame, const Eigen::Vector3d& p, bool zero_is_missing, long* beyond_float) {
  if (zero_is_missing && p.x() == 0 && p.y() == 0 && p.z() == 0) return;
  if (!Trajectories::Storable(p)) {
    ++*beyond_float;
    return;
  }
  cap->points.SetPosition(marker, frame, p);
}

void NoteBeyondFloat(long beyond_float, Capture* cap) {
  if (beyond_float > 0) {
    cap->source.warnings.push_back(std::to_string(beyond_float) +
                                   " samples with coordinates beyond float range (3e38 mm) were read as gaps");
  }
}

void RequireTabSafeLabels(const std::vector<std::string>& labels, const std::string& format) {
  for (const auto& l : labels) {
    if (l.find_first_of("\t\r\n") != std::string::npos) {
      throw Error("the label '" + l + "' has a tab or a line break: " + format + " cannot hold it");
    }
  }
}

std::string CsvField(std::string_view f) {
  if (f.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(f);
  std::string out = "\"";
  for (char c : f) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

bool IsUtf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    int extra = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      extra = 1, cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2, cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3, cp = c & 0x07;
    } else {
      return false;
    }
    if (i + static_cast<std::size_t>(extra) >= s.size()) return false;
    for (int k = 1; k <= extra; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    // Overlong forms, surrogates and code points beyond U+10FFFF are not UTF-8.
    static constexpr std::uint32_t kMin[4] = {0, 0x80, 0x800, 0x10000};
    if (cp < kMin[extra] || (cp >= 0xD800 && cp <= 0xDFFF) || cp > 0x10FFFF) return false;
    i += static_cast<std::size_t>(extra) + 1;
  }
  return true;
}

std::string Latin1ToUtf8(std::string_view s) {
  std::string out;
  out.reserve(s.size() * 2);
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x80) {
      out += ch;
    } else {
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  }
  return out;
}

std::string TextAsUtf8(std::string_view s) { return IsUtf8(s) ? std::string(s) : Latin1ToUtf8(s); }

bool CountDiffers(double header_value, std::size_t found) { return !(header_value == static_cast<double>(found)); }

std::string CountText(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 9e15) return std::to_string(static_cast<long long>(v));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string UnnamedPointLabel(std::size_t k) { return "Point" + std::to_string(k + 1); }

std::vector<std::string> MakeUnique(const std::vector<std::string>& raw_labels,
                                    std::vector<std::string>* warnings) {
  std::vector<std::string> labels;
  labels.reserve(raw_labels.size());
  int latin1 = 0;
  for (const auto& l : raw_labels) {
    labels.push_back(TextAsUtf8(l));
    latin1 += labels.back() != l;
  }
  if (latin1 > 0) warnings->push_back(std::to_string(latin1) + " labels are not UTF-8 and were read as Latin-1");
  std::set<std::string> used(labels.begin(), labels.end());
  std::set<std::string> seen;
  std::vector<std::string> out;
  out.reserve(labels.size());
  for (const auto& label : labels) {
    if (seen.insert(label).second) {
      out.push_back(label);
      continue;
    }
    int k = 2;
    std::string candidate;
    do {
      candidate = label + "_" + std::to_string(k++);
    } while (used.count(candidate) != 0);
    used.insert(candidate);
    seen.insert(candidate);
    warnings->push_back("duplicate label '" + label + "' renamed '" + candidate + "'");
    out.push_back(candidate);
  }
  return out;
}

std::vector<std::string_view> SplitKeepEmpty(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t p = line.find(sep, start);
    if (p == std::string_view::npos) {
      out.push_back(line.substr(start));
      return out;
    }
    out.push_back(line.substr(start, p - start));
    start = p + 1;
  }
}

std::vector<std::string_view> SplitBlanks(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsBlank(line[i])) ++i;
    std::size_t j = i;
    while (j < line.size() && !IsBlank(line[j])) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

std::vector<std::string_view> Lines(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t p = text.find('\n', start);
    if (p == std::string_view::npos) p = text.size();
    std::string_view line = text.substr(start, p - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    out.push_back(line);
    start = p + 1;
  }
  return out;
}

std::optional<double> ParseNumber(std::string_view field, bool* is_gap) {
  std::size_t a = 0, e = field.size();
  while (a < e && IsBlank(field[a])) ++a;
  while (e > a && IsBlank(field[e - 1])) --e;
  field = field.substr(a, e - a);
  *is_gap = false;
  if (field.empty() || field == "nan" || field == "NaN" || field == "NAN" || field == "-nan") {
    *is_gap = true;
    return std::nullopt;
  }
  if (field.front() == '+') field.remove_prefix(1);
  double v = 0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (ec != std::errc() || ptr != field.data() + field.size()) return std::nullopt;
  return v;
}

void AppendFrameRow(std::string* out, const Capture& cap, int f, char sep) {
  *out += std::to_string(cap.first_frame + f);
  *out += sep;
  AppendNumber(out, cap.rate_hz > 0 ? f / cap.rate_hz : 0.0, 6);
  for (int m = 0; m < cap.NumMarkers(); ++m) {
    if (!cap.points.IsValid(m, f)) {
      out->append(3, sep);
      continue;
    }
    const float* p = cap.points.MarkerData(m) + 3 * f;
    for (int c = 0; c < 3; ++c) {
      *out += sep;
      AppendCoordinate(out, p[c]);
    }
  }
  *out += '\n';
}

void AppendCoordinate(std::string* out, float v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  out->append(buf, r.ptr);
}

void AppendNumber(std::string* out, double v, int decimals) {
  char buf[64];
  const auto r = decimals >= 0
                     ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals)
                     : std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, r.ptr);
}

}  // namespace fbm::internal
