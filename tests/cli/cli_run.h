// Helpers of the CLI tests that run the real executable: a per-process scratch folder that
// is removed at exit, reading a file, and running a shell command with its output captured.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

namespace bdflat::test {

// <tmp>/bdflat_<tag>_<pid>, created.
inline std::filesystem::path scratch_dir(const std::string& tag) {
  const auto d =
      std::filesystem::temp_directory_path() / ("bdflat_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

// Removes scratch_dir(tag) when destroyed (a static object: when the test binary exits).
struct ScratchCleanup {
  std::string tag;
  ~ScratchCleanup() {
    std::error_code ec;
    std::filesystem::remove_all(std::filesystem::temp_directory_path() /
                                    ("bdflat_" + tag + "_" + std::to_string(::getpid())),
                                ec);
  }
};

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Runs `cmd` through the shell; returns its exit code (-1 if it did not exit) and its
// stdout + stderr in *out.
inline int run_captured(const std::string& cmd, const std::string& tag, std::string* out) {
  const auto log = scratch_dir(tag) / "cmd.log";
  const int rc = std::system((cmd + " > " + log.string() + " 2>&1").c_str());
  if (out) *out = slurp(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace bdflat::test
