// The output files named on a command line, checked before the work that produces them
// (io::check_output_path): a missing or read-only directory is found at once, not after a
// run of minutes.
#pragma once

#include <initializer_list>
#include <string>

#include "args.h"

namespace bdflat::cli {

// The message for the first of `flags` whose path cannot be written; "" if all can.
std::string unwritable_output(const Args& a, std::initializer_list<const char*> flags);

}  // namespace bdflat::cli
