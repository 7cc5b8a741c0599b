// Implementation of the reader helpers in io/text_scan.h.
#include "io/text_scan.h"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace bdflat::io::detail {

Expected<std::string> read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return make_error(ErrorCode::kIo, path + ": is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(ErrorCode::kIo, path + ": cannot open file for reading");
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) return make_error(ErrorCode::kIo, path + ": read error");
  std::string text = std::move(buf).str();
  // A UTF-8 byte order mark (editors on Windows write one) is not part of any format we read;
  // kept, it glued itself to the first token ("\xEF\xBB\xBFv" is no vertex line).
  if (text.starts_with("\xEF\xBB\xBF")) text.erase(0, 3);
  return text;
}

bool LineCursor::next(std::string_view* line) {
  if (pos_ >= text_.size()) return false;
  // "\n", "\r\n" or a lone "\r" (classic Mac OS files: read as one line before).
  size_t end = text_.find_first_of("\r\n", pos_);
  if (end == std::string_view::npos) end = text_.size();
  *line = text_.substr(pos_, end - pos_);
  pos_ = end + 1;
  if (end < text_.size() && text_[end] == '\r' && pos_ < text_.size() && text_[pos_] == '\n') {
    ++pos_;
  }
  ++line_;
  return true;
}

void split_tokens(std::string_view line, std::vector<std::string_view>* out) {
  out->clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r' ||
                               line[i] == '\v' || line[i] == '\f')) {
      ++i;
    }
    if (i >= line.size() || line[i] == '#') return;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r' &&
           line[i] != '\v' && line[i] != '\f' && line[i] != '#') {
      ++i;
    }
    out->push_back(line.substr(start, i - start));
  }
}

bool parse_double(std::string_view token, double* out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, *out, std::chars_format::general);
  // out-of-range (e.g. 1e400) is reported as a non-number; denormals underflow to 0 fine.
  return ec == std::errc() && ptr == end;
}

bool parse_int(std::string_view token, int64_t* out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, *out);
  return ec == std::errc() && ptr == end;
}

Status check_text(std::string_view text, const std::string& source, const char* format) {
  const size_t nul = text.find('\0');
  if (nul == std::string_view::npos) return ok();
  size_t line = 1;
  for (size_t i = 0; i < nul; ++i) line += is_line_break(text, i) ? 1 : 0;
  return error_at(ErrorCode::kParse, source, line,
                  std::string("binary data (NUL byte) in a text ") + format + " file");
}

Error note_truncation(Error error, std::string_view text, const LineCursor& cursor) {
  // Any line break ends the last line: "\n", "\r\n" or a lone "\r" (LineCursor).
  if (cursor.offset() >= text.size() && !text.empty() && text.back() != '\n' &&
      text.back() != '\r') {
    error.message += " (file truncated? its last line has no line break)";
  }
  return error;
}

Error error_at(ErrorCode code, const std::string& source, size_t line, const std::string& what) {
  return make_error(code, source + ":" + std::to_string(line) + ": " + what);
}

std::string polygon_warning(const std::string& source, size_t count, size_t max_vertices) {
  return source + ": " + std::to_string(count) + " polygon faces (up to " +
         std::to_string(max_vertices) + " vertices) were fan-triangulated";
}

std::string quote(std::string_view token) {
  std::string q(1, '\'');
  q.append(token.substr(0, 32));
  if (token.size() > 32) q.append("...");
  q.push_back('\'');
  return q;
}

}  // namespace bdflat::io::detail
