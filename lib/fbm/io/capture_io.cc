#include "fbm/io/capture_io.h"

#include "fbm/core/error.h"
#include "fbm/io/c3d_reader.h"
#include "fbm/io/csv_writer.h"
#include "fbm/io/file.h"
#include "fbm/io/internal/text.h"
#include "fbm/io/trc.h"
#include "fbm/io/tsv.h"

namespace fbm {
namespace {

std::optional<FileFormat> SniffFormat(std::span<const std::uint8_t> b) {
  const std::string_view text(reinterpret_cast<const char*>(b.data()), std::min<std::size_t>(b.size(), 65536));
  if (text.rfind("PathFileType", 0) == 0) return FileFormat::kTrc;
  if (text.find("MARKER_NAMES\t") != std::string_view::npos) return FileFormat::kTsv;
  if (b.size() >= 512 && b[1] == 0x50) return FileFormat::kC3d;
  return std::nullopt;
}

}  // namespace

std::optional<FileFormat> FormatFromExtension(const std::string& path) {
  const std::string ext = FileExtension(path);
  if (ext == "c3d") return FileFormat::kC3d;
  if (ext == "trc") return FileFormat::kTrc;
  if (ext == "tsv") return FileFormat::kTsv;
  if (ext == "csv") return FileFormat::kCsv;
  return std::nullopt;
}

Capture ReadCapture(const std::string& path, const ReadOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(path + ": " + error);
  const MappedFile file(path);
  const auto bytes = file.bytes();
  auto format = FormatFromExtension(path);
  if (!format || *format == FileFormat::kCsv) format = SniffFormat(bytes);
  if (!format) throw Error(path + ": unknown file format (fbm reads .c3d, .trc and .tsv)");
  const std::string_view text = file.text();
  Capture cap;
  switch (*format) {
    case FileFormat::kC3d: cap = ParseC3d(bytes, path, options, &file); break;
    case FileFormat::kTrc: cap = ParseTrc(text, path, options); break;
    case FileFormat::kTsv: cap = ParseTsv(text, path, options); break;
    case FileFormat::kCsv: break;
  }
  if (cap.NumMarkers() == 0) throw Error(path + ": the file holds no markers");
  if (cap.NumFrames() == 0) throw Error(path + ": the file holds no frames");
  return cap;
}

void WriteCapture(const Capture& capture, const std::string& path, const WriteOptions& options) {
  const auto format = FormatFromExtension(path);
  if (format == FileFormat::kC3d) {
    WriteC3d(capture, path, options.c3d);
  } else if (format == FileFormat::kTrc) {
    WriteTrc(capture, path);
  } else if (format == FileFormat::kTsv) {
    WriteTsv(capture, path);
  } else if (format == FileFormat::kCsv) {
    WriteCsv(capture, path);
  } else {
    throw Error(path + ": cannot write this format (fbm writes .c3d, .trc, .tsv and .csv)");
  }
}

}  // namespace fbm
