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

namespace {

Capture ParseCaptureOf(std::span<const std::uint8_t> bytes, const std::string& name, std::optional<FileFormat> format,
                       const ReadOptions& options, const MappedFile* file) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(name + ": " + error);
  if (!format || *format == FileFormat::kCsv) format = SniffFormat(bytes);
  if (!format) throw Error(name + ": unknown file format (fbm reads .c3d, .trc and .tsv)");
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  Capture cap;
  switch (*format) {
    case FileFormat::kC3d: cap = ParseC3d(bytes, name, options, file); break;
    case FileFormat::kTrc: cap = ParseTrc(text, name, options); break;
    case FileFormat::kTsv: cap = ParseTsv(text, name, options); break;
    case FileFormat::kCsv: break;
  }
  if (cap.NumMarkers() == 0) throw Error(name + ": the file holds no markers");
  if (cap.NumFrames() == 0) throw Error(name + ": the file holds no frames");
  return cap;
}

}  // namespace

Capture ParseCapture(std::span<const std::uint8_t> bytes, const std::string& name, std::optional<FileFormat> format,
                     const ReadOptions& options) {
  return ParseCaptureOf(bytes, name, format, options, nullptr);
}

Capture ReadCapture(const std::string& path, const ReadOptions& options) {
  const MappedFile file(path);
  return ParseCaptureOf(file.bytes(), path, FormatFromExtension(path), options, &file);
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
