// Implementation of output_check.h.
#include "output_check.h"

#include <algorithm>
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
                            std::initializer_list<const char*> inputs,
                            std::initializer_list<InPlace> in_place) {
  struct Input {
    std::string flag;  // "" for a positional argument
    std::string what;
    std::string path;
  };
  std::vector<Input> in;
  for (const std::string& p : a.positional) in.push_back({"", "the input " + p, p});
  for (const char* flag : inputs) {
    if (auto p = a.get(flag)) in.push_back({flag, std::string("the input of ") + flag, *p});
  }
  auto allowed = [&](const std::string& output, const std::string& input) {
    return std::any_of(in_place.begin(), in_place.end(), [&](const InPlace& pair) {
      return output == pair.output && input == pair.input;
    });
  };
  std::vector<std::pair<std::string, std::string>> out;
  for (const char* flag : outputs) {
    auto p = a.get(flag);
    if (!p) continue;
    for (const Input& i : in) {
      if (same_file(*p, i.path) && !allowed(flag, i.flag)) {
        return *p + ": the output of " + flag + " is " + i.what + "; the run would overwrite it";
      }
    }
    for (const auto& [other, q] : out) {
      if (same_file(*p, q)) return *p + ": " + flag + " and " + other + " name the same file";
    }
    out.emplace_back(flag, *p);
  }
  return "";
}

}  // namespace bdflat::cli
