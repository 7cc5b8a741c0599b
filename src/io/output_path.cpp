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
  // The writers replace PATH by a rename: that would turn a device (/dev/null), a FIFO or a
  // socket into a regular file and a symbolic link into a file of its own.
  const fs::file_status own = fs::symlink_status(path, ec);
  if (fs::is_symlink(own)) {
    return bad(
        "is a symbolic link: bdflat replaces an output file as a whole and would replace "
        "the link itself; give the path it points to");
  }
  if (fs::exists(own) && !fs::is_regular_file(own)) {
    return bad(
        "is not a regular file (a device, FIFO or socket): bdflat replaces an output file "
        "as a whole; give a file path");
  }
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
  if (auto ok_path = check_output_path(path); !ok_path) return ok_path;  // not over /dev/null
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
