#pragma once
// One column of numbers from a CSV or plain-text file, as `fbm gmm` fits it.

#include <string>
#include <string_view>
#include <vector>

namespace fbm {

struct ValuesColumn {
  std::vector<double> values;
  std::vector<int> lines;  // 1-based line of each value, for messages
};

// The numbers in 1-based `column` of `text`: fields split at commas, else at tabs, else at runs
// of blanks; a first line that is not a number is a header; empty and NaN cells are skipped.
// fbm::Error naming `name` (and the line) for a column below 1 or missing, a cell that is not a number or
// one that is not finite, and when the column holds no number at all.
ValuesColumn ParseValuesColumn(std::string_view text, const std::string& name, int column);

}  // namespace fbm
