// Internal helpers of the mesh/cone readers: whole-file reading, a line cursor that
// counts lines, whitespace tokenization, strict number parsing (the whole token must
// be a number; std::from_chars, so locale independent), and "file:line: what" errors.
// We parse OBJ/OFF/PLY ourselves (no third-party reader) because every error must
// name the file and the line (or byte offset) where it happened.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "kernels/expected.h"

namespace bdflat::io::detail {

// The whole file as bytes, without a leading UTF-8 byte order mark; ErrorCode::kIo naming
// the path if it cannot be read.
Expected<std::string> read_file(const std::string& path);

class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : text_(text) {}
  // Next line without its terminator ("\n", "\r\n" or a lone "\r"); false at end of text.
  bool next(std::string_view* line);
  // 1-based number of the line last returned by next().
  [[nodiscard]] size_t line_number() const { return line_; }
  // Byte offset of the first byte not yet returned.
  [[nodiscard]] size_t offset() const { return pos_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  size_t line_ = 0;
};

// True if text[i] ends a line as LineCursor splits them: a '\n', a lone '\r', or the '\r' of
// "\r\n" (whose '\n' belongs to the same break and is false). For counting lines elsewhere.
[[nodiscard]] inline bool is_line_break(std::string_view text, size_t i) {
  return text[i] == '\r' || (text[i] == '\n' && (i == 0 || text[i - 1] != '\r'));
}

// Whitespace-separated tokens of `line`, up to a '#' comment; clears *out first.
void split_tokens(std::string_view line, std::vector<std::string_view>* out);

// Whole-token parses; accept a leading '+'. parse_double accepts "nan"/"inf" (callers
// check finiteness to give a precise message).
bool parse_double(std::string_view token, double* out);
bool parse_int(std::string_view token, int64_t* out);

// A text format never holds a NUL byte: "<source>:<line>: binary data (NUL byte) in a text
// <format> file" for the first one, so a binary or corrupt file is named as such instead of
// being skipped line by line into "empty mesh".
Status check_text(std::string_view text, const std::string& source, const char* format);

// Appends a hint when the error is on a last line that lacks its line break.
Error note_truncation(Error error, std::string_view text, const LineCursor& cursor);

Error error_at(ErrorCode code, const std::string& source, size_t line, const std::string& what);
// "<source>: N polygon faces (up to K vertices) were fan-triangulated".
std::string polygon_warning(const std::string& source, size_t count, size_t max_vertices);
// Shortens a token for messages ("'abc'", cut at 32 characters).
std::string quote(std::string_view token);

}  // namespace bdflat::io::detail
