#include "fbm/io/tsv.h"

#include <cmath>
#include <map>

#include "fbm/core/error.h"
#include "fbm/io/file.h"
#include "fbm/io/internal/text.h"

namespace fbm {

Capture ReadTsv(const std::string& path, const ReadOptions& options) {
  const MappedFile file(path);
  return ParseTsv(file.text(), path, options);
}

Capture ParseTsv(std::string_view text, const std::string& name, const ReadOptions& options) {
  auto fail = [&](const std::string& what) { internal::FailFile(name, what); };
  if (text.empty()) fail("empty file");
  const auto lines = internal::Lines(text);
  std::map<std::string, std::vector<std::string>> header;
  std::size_t row0 = 0;
  bool frame_time_columns = false;
  for (; row0 < lines.size(); ++row0) {
    const auto fields = internal::SplitKeepEmpty(lines[row0], '\t');
    const std::string key = internal::Trim(fields[0]);
    if (key.empty() && fields.size() <= 1) continue;
    bool gap;
    if (internal::ParseNumber(key, &gap) || (gap && fields.size() > 1)) break;  // first data row
    if (key == "Frame") {  // the column-name row of newer QTM exports
      frame_time_columns = true;
      ++row0;
      break;
    }
    std::vector<std::string> v;
    for (std::size_t i = 1; i < fields.size(); ++i) v.push_back(internal::Trim(fields[i]));
    header[key] = v;
  }
  auto it = header.find("MARKER_NAMES");
  if (it == header.end()) fail("not a Qualisys TSV file: no MARKER_NAMES line");
  // One field per marker: an empty name inside the list keeps its place (and its columns) as
  // Point<k+1>; empty fields after the last name are a trailing tab.
  std::vector<std::string> names(it->second.begin(), it->second.end());
  while (!names.empty() && internal::Trim(names.back()).empty()) names.pop_back();
  if (names.empty()) fail("MARKER_NAMES lists no markers");
  int unnamed = 0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (internal::Trim(names[k]).empty()) names[k] = internal::UnnamedPointLabel(k), ++unnamed;
  }
  auto number = [&](const char* key) -> std::optional<double> {
    auto h = header.find(key);
    if (h == header.end() || h->second.empty()) return std::nullopt;
    bool gap;
    return internal::ParseNumber(h->second[0], &gap);
  };
  Capture cap;
  cap.source.path = name;
  cap.source.format = "tsv";
  cap.source.units_text = "mm";
  if (auto nm = number("NO_OF_MARKERS"); nm && internal::CountDiffers(*nm, names.size())) {
    cap.source.warnings.push_back("NO_OF_MARKERS says " + internal::CountText(*nm) +
                                  " but MARKER_NAMES lists " + std::to_string(names.size()));
  }
  const auto rate = number("FREQUENCY");
  if (!rate || !(*rate > 0)) fail("no valid FREQUENCY in the header");
  cap.rate_hz = *rate;
  if (unnamed > 0) cap.source.warnings.push_back(std::to_string(unnamed) + " markers have no name in MARKER_NAMES and were named PointN");
  cap.labels = internal::MakeUnique(names, &cap.source.warnings);

  std::vector<std::string_view> rows;
  std::vector<std::size_t> row_line;
  for (std::size_t i = row0; i < lines.size(); ++i) {
    if (internal::Trim(lines[i]).empty()) continue;
    rows.push_back(lines[i]);
    row_line.push_back(i + 1);
  }
  if (rows.empty()) fail("no data rows");
  if (auto nf = number("NO_OF_FRAMES"); nf && internal::CountDiffers(*nf, rows.size())) {
    cap.source.warnings.push_back("NO_OF_FRAMES says " + internal::CountText(*nf) +
                                  " but the file has " + std::to_string(rows.size()) + " rows");
  }
  const std::size_t nm = names.size();
  // Without a column-name row, a row of 3M + 2 fields has Frame and Time columns.
  if (!frame_time_columns) {
    auto f = internal::SplitKeepEmpty(rows[0], '\t');
    while (!f.empty() && internal::Trim(f.back()).empty() && f.size() > 3 * nm) f.pop_back();
    frame_time_columns = f.size() == 3 * nm + 2;
  }
  const std::size_t skip = frame_time_columns ? 2 : 0;
  if (rows.size() > 0x7FFFFFFF) fail("absurd size");
  cap.points = Trajectories(static_cast<int>(nm), static_cast<int>(rows.size()));
  long beyond_float = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto fields = internal::SplitKeepEmpty(rows[r], '\t');
    if (r == 0 && skip == 2) {
      bool gap;
      if (auto fr = internal::ParseNumber(fields[0], &gap); fr && std::abs(*fr) < 9e15) cap.first_frame = static_cast<std::int64_t>(*fr);
    }
    for (std::size_t m = 0; m < nm; ++m) {
      double xyz[3] = {0, 0, 0};
      bool missing = false;
      for (std::size_t c = 0; c < 3; ++c) {
        const std::size_t col = skip + 3 * m + c;
        if (col >= fields.size()) {
          missing = true;
          continue;
        }
        bool gap;
        auto v = internal::ParseNumber(fields[col], &gap);
        if (!v && !gap) {
          fail("line " + std::to_string(row_line[r]) + ", column " + std::to_string(col + 1) + ": '" +
               internal::Trim(fields[col]) + "' is not a number");
        }
        if (!v || !std::isfinite(*v)) {
          missing = true;
        } else {
          xyz[c] = *v;
        }
      }
      if (missing) continue;
      internal::StoreTextSample(&cap, static_cast<int>(m), static_cast<int>(r), Eigen::Vector3d(xyz[0], xyz[1], xyz[2]),
                                options.zero_is_missing, &beyond_float);
    }
  }
  internal::NoteBeyondFloat(beyond_float, &cap);
  return cap;
}

std::string EncodeTsv(const Capture& cap) {
  const int nm = cap.NumMarkers(), nf = cap.NumFrames();
  internal::RequireTabSafeLabels(cap.labels, "TSV");
  std::string out;
  out.reserve(static_cast<std::size_t>(nm) * nf * 30 + 4096);
  std::string rate;
  internal::AppendNumber(&rate, cap.rate_hz);
  out += "NO_OF_FRAMES\t" + std::to_string(nf) + "\n";
  out += "NO_OF_CAMERAS\t0\n";
  out += "NO_OF_MARKERS\t" + std::to_string(nm) + "\n";
  out += "FREQUENCY\t" + rate + "\n";
  out += "NO_OF_ANALOG\t0\nANALOG_FREQUENCY\t0\nDESCRIPTION\t--\nDATA_INCLUDED\t3D\n";
  out += "MARKER_NAMES";
  for (const auto& l : cap.labels) out += "\t" + l;
  out += "\nFrame\tTime";
  for (const auto& l : cap.labels) out += "\t" + l + " X\t" + l + " Y\t" + l + " Z";
  out += "\n";
  for (int f = 0; f < nf; ++f) internal::AppendFrameRow(&out, cap, f, '\t');
  return out;
}

void WriteTsv(const Capture& capture, const std::string& path) { WriteFileAtomically(path, EncodeTsv(capture)); }

}  // namespace fbm
