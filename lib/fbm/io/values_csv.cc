#include "fbm/io/values_csv.h"

#include <cmath>

#include "fbm/core/error.h"
#include "fbm/io/internal/text.h"

namespace fbm {

ValuesColumn ParseValuesColumn(std::string_view text, const std::string& name, int column) {
  if (column < 1) throw Error(name + ": column " + std::to_string(column) + " does not exist (columns count from 1)");
  ValuesColumn out;
  const auto lines = internal::Lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (internal::Trim(lines[i]).empty()) continue;
    const std::string where = name + ": line " + std::to_string(i + 1);
    const char sep = lines[i].find(',') != std::string_view::npos ? ',' : '\t';
    const auto fields = sep == '\t' && lines[i].find('\t') == std::string_view::npos ? internal::SplitBlanks(lines[i])
                                                                                    : internal::SplitKeepEmpty(lines[i], sep);
    if (static_cast<int>(fields.size()) < column) throw Error(where + " has no column " + std::to_string(column));
    bool gap = false;
    const auto v = internal::ParseNumber(fields[static_cast<std::size_t>(column - 1)], &gap);
    if (!v) {
      if (i == 0 && !gap) continue;  // a header
      if (gap) continue;             // an empty cell: unknown
      throw Error(where + ": '" + internal::TextAsUtf8(internal::Trim(fields[static_cast<std::size_t>(column - 1)])) +
                  "' is not a number");
    }
    if (!std::isfinite(*v)) throw Error(where + ": not a finite number");
    out.values.push_back(*v);
    out.lines.push_back(static_cast<int>(i + 1));
  }
  if (out.values.empty()) throw Error(name + ": no numbers in column " + std::to_string(column));
  return out;
}

}  // namespace fbm
