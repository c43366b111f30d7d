#pragma once
// Small text helpers shared by the readers and writers.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace fbm {
struct Capture;
}

namespace fbm::internal {

// Throws fbm::Error("NAME: WHAT").
[[noreturn]] void FailFile(const std::string& name, const std::string& what);

// Without leading and trailing blanks (space, tab, CR, LF, NUL).
std::string Trim(std::string_view s);

// "Subject:LASI" -> "LASI"; a label without ':' is returned as it is.
std::string StripSubjectPrefix(const std::string& label);

// Labels as fbm keeps them: bytes that are not UTF-8 decoded as Latin-1 (what Windows
// acquisition software writes: "\xC9paule" is "Épaule"), with one warning; then duplicates made
// unique (a second "RKNE" becomes "RKNE_2", with a warning).
std::vector<std::string> MakeUnique(const std::vector<std::string>& labels,
                                    std::vector<std::string>* warnings);

// Whether a header count (NumFrames, NO_OF_MARKERS, ...) as parsed differs from the count found,
// and the header's value as text for the warning: any double, never cast out of range.
bool CountDiffers(double header_value, std::size_t found);
std::string CountText(double header_value);

// The label of the k-th (0-based) point when its file gives none, as every reader names it:
// "Point<k+1>" (the C3D convention for unlabelled points).
std::string UnnamedPointLabel(std::size_t k);

// Stores a sample a text reader parsed (mm): a gap when it is exactly (0,0,0) and
// zero_is_missing, a gap counted in *beyond_float when not Trajectories::Storable.
void StoreTextSample(Capture* capture, int marker, int frame, const Eigen::Vector3d& position_mm, bool zero_is_missing,
                     long* beyond_float);
// The reader's warning for samples beyond float range, when there were any.
void NoteBeyondFloat(long beyond_float, Capture* capture);

// fbm::Error naming the first label with a tab or a line break, which a tab-separated format
// (TRC, TSV) cannot hold.
void RequireTabSafeLabels(const std::vector<std::string>& labels, const std::string& format);

// A CSV field as RFC 4180 writes it: in double quotes, inner quotes doubled, when it holds a
// comma, a quote or a line break; otherwise as it is.
std::string CsvField(std::string_view field);

// Whether the bytes are well-formed UTF-8 (no overlong forms, surrogates or code points beyond
// U+10FFFF).
bool IsUtf8(std::string_view bytes);
// Each byte as the Latin-1 (ISO 8859-1) character of that code, in UTF-8.
std::string Latin1ToUtf8(std::string_view bytes);
// The bytes when they are UTF-8, else Latin1ToUtf8.
std::string TextAsUtf8(std::string_view bytes);

// Splits at every `sep` and keeps empty fields ("a\t\tb" -> {"a", "", "b"}).
std::vector<std::string_view> SplitKeepEmpty(std::string_view line, char sep);

// Splits at runs of blanks (spaces and tabs); no empty fields.
std::vector<std::string_view> SplitBlanks(std::string_view line);

// The lines of a text, without their "\n" or "\r\n".
std::vector<std::string_view> Lines(std::string_view text);

// Parses a whole field as a number. Blank, "nan" or "NaN" give nullopt with *is_gap = true;
// anything else that is not a number gives nullopt with *is_gap = false.
std::optional<double> ParseNumber(std::string_view field, bool* is_gap);

// Appends one data row of a text export: frame number (as the source counts), time in s from the
// first frame, then x y z per marker with 6 decimals, a gap as three empty cells; then '\n'.
void AppendFrameRow(std::string* out, const Capture& capture, int frame, char separator);

// Appends a number in the shortest form that reads back to the same double (std::to_chars),
// or with `decimals` fixed decimals when decimals >= 0.
void AppendNumber(std::string* out, double v, int decimals = -1);
// A stored coordinate in the shortest fixed-point form that reads back to the same float: a
// capture written as text (TRC, TSV, CSV) reads back sample for sample as it was.
void AppendCoordinate(std::string* out, float v);

}  // namespace fbm::internal
