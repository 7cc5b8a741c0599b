// Implementation of io/output_path.h.
#include "io/output_path.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace bdflat::io {

Status check_output_path(const std::string& path) {
  namespace fs = std::filesystem;
  auto bad = [&](const std::string& what) {
    return make_error(ErrorCode::kIo, path + ": " + what);
  };
  if (path.empty()) return make_error(ErrorCode::kIo, "empty output path");
  std::error_code ec;
  if (fs::is_directory(path, ec)) return bad("is a directory, not a file");
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st))
    return bad("cannot write it: directory '" + dir.string() + "' does not exist");
  if (!fs::is_directory(st))
    return bad("cannot write it: '" + dir.string() + "' is not a directory");
  // The writers create a temporary file in `dir` and rename it over `path`.
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    return bad("cannot write it: no permission to create files in '" + dir.string() + "'");
  }
  return ok();
}

Status write_text_file(const std::string& path, const std::string& text, const std::string& what) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return make_error(ErrorCode::kIo, path + ": cannot write the " + what);
    f << text;
    f.flush();
    if (!f) {
      (void)std::remove(tmp.c_str());
      return make_error(ErrorCode::kIo, path + ": cannot write the " + what);
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    (void)std::remove(tmp.c_str());
    return make_error(ErrorCode::kIo, path + ": cannot rename the " + what + " into place");
  }
  return ok();
}

}  // namespace bdflat::io
