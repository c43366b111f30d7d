#include "fbm/io/trc.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>

#include "fbm/core/error.h"
#include "fbm/io/file.h"
#include "fbm/io/internal/text.h"

namespace fbm {

Capture ReadTrc(const std::string& path, const ReadOptions& options) {
  const MappedFile file(path);
  return ParseTrc(file.text(), path, options);
}

Capture ParseTrc(std::string_view text, const std::string& name, const ReadOptions& options) {
  auto fail = [&](const std::string& what) { internal::FailFile(name, what); };
  if (text.empty()) fail("empty file");
  const auto lines = internal::Lines(text);
  if (lines.empty() || internal::Trim(lines[0]).rfind("PathFileType", 0) != 0) {
    fail("not a TRC file: the first line does not start with PathFileType");
  }
  if (lines.size() < 5) fail("truncated TRC header: fewer than 5 lines");
  const auto keys = internal::SplitBlanks(lines[1]);
  const auto values = internal::SplitBlanks(lines[2]);
  std::map<std::string, std::string> header;
  for (std::size_t i = 0; i < keys.size() && i < values.size(); ++i) {
    header[std::string(keys[i])] = std::string(values[i]);
  }
  if (keys.size() != values.size()) {
    fail("malformed TRC header: " + std::to_string(keys.size()) + " names but " +
         std::to_string(values.size()) + " values on lines 2-3");
  }
  auto number = [&](const char* key) -> std::optional<double> {
    auto it = header.find(key);
    if (it == header.end()) return std::nullopt;
    bool gap;
    return internal::ParseNumber(it->second, &gap);
  };

  Capture cap;
  cap.source.path = name;
  cap.source.format = "trc";
  double unit_scale = 1.0;
  if (auto it = header.find("Units"); it != header.end()) {
    cap.source.units_text = it->second;
    auto unit = ParseLengthUnit(it->second);
    if (!unit) fail("unknown Units '" + it->second + "' (expected mm, cm or m)");
    cap.source.units = *unit;
    unit_scale = MillimetresPer(*unit);
  } else {
    cap.source.warnings.push_back("no Units field; millimetres assumed");
  }

  // Marker names: line 4, "Frame#<TAB>Time<TAB>name<TAB><TAB><TAB>name ...".
  // A name stands over the first of its marker's three columns: marker k's is field 2 + 3k, so a
  // marker without a name (an empty field there) keeps its columns and is named Point<k+1>. A row
  // whose names are not on that grid (a writer that separates them by single tabs) is read name by
  // name.
  const auto fields4 = internal::SplitKeepEmpty(lines[3], '\t');
  if (fields4.size() < 2 || internal::Trim(fields4[0]).rfind("Frame", 0) != 0) {
    fail("line 4 is not the Frame#/Time/marker-name row");
  }
  std::vector<std::string> names;
  std::size_t last_named = 0;
  bool on_grid = true;
  for (std::size_t f = 2; f < fields4.size(); ++f) {
    if (internal::Trim(fields4[f]).empty()) continue;
    last_named = f;
    on_grid = on_grid && (f - 2) % 3 == 0;
  }
  if (last_named == 0) fail("no markers named on line 4");
  int unnamed = 0;
  for (std::size_t f = 2; f <= last_named; ++f) {
    std::string t = internal::Trim(fields4[f]);
    if (on_grid) {
      if ((f - 2) % 3 != 0) continue;
      if (t.empty()) t = internal::UnnamedPointLabel(names.size()), ++unnamed;
    } else if (t.empty()) {
      continue;
    }
    names.push_back(t);
  }
  if (unnamed > 0) cap.source.warnings.push_back(std::to_string(unnamed) + " markers have no name on line 4 and were named PointN");
  if (auto nm = number("NumMarkers"); nm && internal::CountDiffers(*nm, names.size())) {
    cap.source.warnings.push_back("NumMarkers says " + internal::CountText(*nm) +
                                  " but line 4 names " + std::to_string(names.size()) + " markers");
  }
  const std::size_t nm = names.size();
  cap.labels = internal::MakeUnique(names, &cap.source.warnings);

  // Data rows: everything after line 5 that is not blank.
  std::vector<std::string_view> rows;
  std::vector<std::size_t> row_line;
  for (std::size_t i = 5; i < lines.size(); ++i) {
    if (internal::Trim(lines[i]).empty()) continue;
    rows.push_back(lines[i]);
    row_line.push_back(i + 1);
  }
  if (rows.empty()) fail("no data rows");
  if (auto nf = number("NumFrames"); nf && internal::CountDiffers(*nf, rows.size())) {
    cap.source.warnings.push_back("NumFrames says " + internal::CountText(*nf) +
                                  " but the file has " + std::to_string(rows.size()) + " rows");
  }
  if (rows.size() > 0x7FFFFFFF || nm > 0x7FFFFFFF) fail("absurd size");
  cap.points = Trajectories(static_cast<int>(nm), static_cast<int>(rows.size()));
  std::vector<double> times;
  long beyond_float = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto fields = rows[r].find('\t') != std::string_view::npos
                            ? internal::SplitKeepEmpty(rows[r], '\t')
                            : internal::SplitBlanks(rows[r]);
    auto cell = [&](std::size_t c, bool* gap) -> std::optional<double> {
      if (c >= fields.size()) {
        *gap = true;
        return std::nullopt;
      }
      auto v = internal::ParseNumber(fields[c], gap);
      if (!v && !*gap) {
        fail("line " + std::to_string(row_line[r]) + ", column " + std::to_string(c + 1) + ": '" +
             internal::Trim(fields[c]) + "' is not a number");
      }
      if (v && !std::isfinite(*v)) *gap = true;
      return v;
    };
    bool gap = false;
    if (r == 0) {
      if (auto frame = cell(0, &gap); frame && std::abs(*frame) < 9e15) cap.first_frame = static_cast<std::int64_t>(*frame);
    }
    if (auto t = cell(1, &gap); t) times.push_back(*t);
    for (std::size_t m = 0; m < nm; ++m) {
      double xyz[3] = {0, 0, 0};
      bool missing = false;
      for (int c = 0; c < 3; ++c) {
        auto v = cell(2 + 3 * m + c, &gap);
        if (!v || gap) {
          missing = true;
        } else {
          xyz[c] = *v;
        }
      }
      if (missing) continue;
      internal::StoreTextSample(&cap, static_cast<int>(m), static_cast<int>(r),
                                Eigen::Vector3d(xyz[0], xyz[1], xyz[2]) * unit_scale, options.zero_is_missing, &beyond_float);
    }
  }
  internal::NoteBeyondFloat(beyond_float, &cap);
  if (auto rate = number("DataRate"); rate && *rate > 0) {
    cap.rate_hz = *rate;
  } else if (times.size() >= 2 && times.back() > times.front()) {
    cap.rate_hz = static_cast<double>(times.size() - 1) / (times.back() - times.front());
    cap.source.warnings.push_back("no usable DataRate; the rate was taken from the Time column");
  } else {
    fail("no usable DataRate and no Time column to take the rate from");
  }
  return cap;
}

namespace {

// The file's text, handed to `sink` in pieces of about 1 MiB.
void EncodeTrcTo(const Capture& cap, const std::string& file_name, const std::function<void(std::string_view)>& sink) {
  internal::RequireTabSafeLabels(cap.labels, "TRC");
  const int nm = cap.NumMarkers();
  const int nf = cap.NumFrames();
  std::string out;
  auto rate = [&] {
    std::string s;
    internal::AppendNumber(&s, cap.rate_hz);  // shortest round trip
    return s;
  }();
  out += "PathFileType\t4\t(X/Y/Z)\t" + file_name + "\n";
  out += "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";
  out += rate + "\t" + rate + "\t" + std::to_string(nf) + "\t" + std::to_string(nm) + "\tmm\t" + rate +
         "\t" + std::to_string(cap.first_frame) + "\t" + std::to_string(nf) + "\n";
  out += "Frame#\tTime";
  for (const auto& l : cap.labels) out += "\t" + l + "\t\t";
  out += "\n\t";
  for (int m = 1; m <= nm; ++m) {
    const std::string k = std::to_string(m);
    out += "\tX" + k + "\tY" + k + "\tZ" + k;
  }
  out += "\n\n";
  constexpr std::size_t kPiece = std::size_t{1} << 20;
  for (int f = 0; f < nf; ++f) {
    internal::AppendFrameRow(&out, cap, f, '\t');
    if (out.size() >= kPiece) sink(out), out.clear();
  }
  sink(out);
}

}  // namespace

std::string EncodeTrc(const Capture& cap, const std::string& file_name) {
  std::string out;
  out.reserve(static_cast<std::size_t>(cap.NumMarkers()) * cap.NumFrames() * 36 + 4096);
  EncodeTrcTo(cap, file_name, [&](std::string_view piece) { out.append(piece); });
  return out;
}

void WriteTrc(const Capture& capture, const std::string& path) {
  AtomicFileWriter out(path);
  EncodeTrcTo(capture, std::filesystem::path(path).filename().string(), [&](std::string_view piece) { out.Write(piece); });
  out.Commit();
}

}  // namespace fbm
