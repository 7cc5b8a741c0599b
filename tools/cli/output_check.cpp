// Implementation of output_check.h.
#include "output_check.h"

#include <filesystem>
#include <utility>
#include <vector>

#include "io/output_path.h"

namespace bdflat::cli {
namespace {

// Same file: equivalent if both exist (hard links, "./m.obj" vs "m.obj"), else the same
// absolute normal path.
bool same_file(const std::string& p, const std::string& q) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(p, ec) && fs::exists(q, ec)) return fs::equivalent(p, q, ec);
  const fs::path a = fs::weakly_canonical(p, ec), b = fs::weakly_canonical(q, ec);
  return !a.empty() && a == b;
}

}  // namespace

std::string unwritable_output(const Args& a, std::initializer_list<const char*> flags) {
  for (const char* flag : flags) {
    if (auto path = a.get(flag)) {
      if (auto w = io::check_output_path(*path); !w) return w.error().message;
    }
  }
  return "";
}

std::string clashing_output(const Args& a,
                            std::initializer_list<const char*> outputs,
                            std::initializer_list<const char*> inputs) {
  std::vector<std::pair<std::string, std::string>> in;  // (what, path)
  for (const std::string& p : a.positional) in.emplace_back("the input " + p, p);
  for (const char* flag : inputs) {
    if (auto p = a.get(flag)) in.emplace_back(std::string("the input of ") + flag, *p);
  }
  std::vector<std::pair<std::string, std::string>> out;
  for (const char* flag : outputs) {
    auto p = a.get(flag);
    if (!p) continue;
    for (const auto& [what, q] : in) {
      if (same_file(*p, q))
        return *p + ": the output of " + flag + " is " + what + "; the run would overwrite it";
    }
    for (const auto& [other, q] : out) {
      if (same_file(*p, q)) return *p + ": " + flag + " and " + other + " name the same file";
    }
    out.emplace_back(flag, *p);
  }
  return "";
}

}  // namespace bdflat::cli
