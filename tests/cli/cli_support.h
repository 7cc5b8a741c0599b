// Helpers of the CLI tests (one executable, bdflat_tests_cli): the paths they use, a
// per-process scratch directory removed when the binary exits, running a command for its
// exit code, and reading a file whole.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

namespace bdflat::cli_test {

inline const std::string kExe = BDFLAT_EXE;                 // the bdflat under test
inline const std::string kData = BDFLAT_TEST_DATA_DIR;      // tests/data
inline const std::string kShared = BDFLAT_SHARED_DATA_DIR;  // ../shared/data (may be absent)
inline const std::string kVerify = std::string(BDFLAT_SHARED_TOOLS_DIR) + "/verify_uv.py";

inline std::filesystem::path scratch_dir() {
  return std::filesystem::temp_directory_path() / ("bdflat_cli_test_" + std::to_string(::getpid()));
}

// Removes the scratch directory at exit (one object for the whole binary).
struct ScratchCleanup {
  ~ScratchCleanup() {
    std::error_code ec;
    std::filesystem::remove_all(scratch_dir(), ec);
  }
};
inline const ScratchCleanup kScratchCleanup;

// A path NAME inside the scratch directory (created on first use).
inline std::filesystem::path scratch(const std::string& name) {
  std::filesystem::create_directories(scratch_dir());
  return scratch_dir() / name;
}

// scratch(NAME) as a string, for building command lines.
inline std::string scratch_file(const std::string& name) { return scratch(name).string(); }

// Exit code of `cmd` run by the shell with stdout and stderr discarded; -1 if it did not
// exit normally.
inline int run(const std::string& cmd) {
  const int rc = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Exit code of `cmd` (-1 if it did not exit normally) with its stdout + stderr in *out.
inline int run(const std::string& cmd, std::string* out) {
  const std::string log = scratch("cmd.log").string();
  const int rc = std::system((cmd + " > '" + log + "' 2>&1").c_str());
  std::ifstream f(log, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  *out = ss.str();
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// An n x m torus (2nm triangles, genus 1: flat without cones).
inline void write_torus(const std::filesystem::path& path, int n, int m) {
  std::ofstream f(path);
  const double pi = std::acos(-1.0), R = 1.0, r = 0.35;
  char line[128];
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const double u = 2 * pi * i / n, v = 2 * pi * j / m;
      std::snprintf(line, sizeof line, "v %.9f %.9f %.9f\n", (R + r * std::cos(v)) * std::cos(u),
                    (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
      f << line;
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const int a = i * m + j + 1, b = ((i + 1) % n) * m + j + 1,
                c = ((i + 1) % n) * m + (j + 1) % m + 1, d = i * m + (j + 1) % m + 1;
      f << "f " << a << ' ' << b << ' ' << c << "\nf " << a << ' ' << c << ' ' << d << '\n';
    }
  }
}

// verify_uv.py wants `index angle` lines: converts a Th_hat (one angle per vertex) into a
// scratch file and returns its path.
inline std::string th_hat_to_cones(const std::string& th_hat) {
  const std::filesystem::path out =
      scratch(std::filesystem::path(th_hat).filename().string() + ".cones");
  std::ifstream in(th_hat);
  std::ofstream o(out);
  o.precision(17);
  double v = 0;
  for (int i = 0; in >> v; ++i) o << i << " " << v << "\n";
  return out.string();
}

inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace bdflat::cli_test
