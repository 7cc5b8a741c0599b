// Implementation of output_check.h.
#include "output_check.h"

#include "io/output_path.h"

namespace bdflat::cli {

std::string unwritable_output(const Args& a, std::initializer_list<const char*> flags) {
  for (const char* flag : flags) {
    if (auto path = a.get(flag)) {
      if (auto w = io::check_output_path(*path); !w) return w.error().message;
    }
  }
  return "";
}

}  // namespace bdflat::cli
