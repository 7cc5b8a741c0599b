#include "usage.h"

#include <algorithm>
#include <cstdio>

namespace bdflat::cli {

int usage_error(const std::string& command, const std::string& message) {
  std::fprintf(stderr, "bdflat %s: %s (see 'bdflat %s --help')\n", command.c_str(), message.c_str(),
               command.c_str());
  return kExitUsage;
}

int failure(const std::string& command, const std::string& message) {
  std::string one_line = message;
  std::replace(one_line.begin(), one_line.end(), '\n', ' ');
  std::fprintf(stderr, "bdflat %s: %s\n", command.c_str(), one_line.c_str());
  return kExitFailure;
}

std::string option_words(std::string message, std::initializer_list<OptionName> names) {
  for (const OptionName& n : names) {
    const std::string field = n.field;
    if (auto at = message.find(field); at != std::string::npos) {
      message.replace(at, field.size(), n.option);
    }
  }
  return message;
}

std::string mesh_error_message(const std::string& mesh_path, const Error& e) {
  return e.code == ErrorCode::kInvalidMesh ? mesh_path + ": " + e.message : e.message;
}

}  // namespace bdflat::cli
