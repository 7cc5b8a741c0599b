// Helpers of the CLI tests (tests/cli/, which run the real executable): run a command and
// get its exit code, read a file, and a per-process scratch directory that is removed when
// the test binary exits.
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

// Exit code of `cmd` run by the shell with stdout and stderr discarded; -1 if it did not
// exit normally.
inline int run(const std::string& cmd) {
  const int rc = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// The whole file ("" if it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline std::filesystem::path scratch_dir() {
  return std::filesystem::temp_directory_path() / ("bdflat_cli_test_" + std::to_string(::getpid()));
}

// A path in the scratch directory (created on first use).
inline std::filesystem::path scratch(const std::string& name) {
  std::filesystem::create_directories(scratch_dir());
  return scratch_dir() / name;
}

// Removes the scratch directory when the test binary exits (one instance per program).
struct ScratchCleanup {
  ~ScratchCleanup() {
    std::error_code ec;
    std::filesystem::remove_all(scratch_dir(), ec);
  }
};
inline const ScratchCleanup kScratchCleanup;

}  // namespace bdflat::test
