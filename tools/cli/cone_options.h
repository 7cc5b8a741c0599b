// The cone options of every command that reads a cone file (`param`, `info`): one set of
// names, one help text, one reader, so a flag accepted by one command is accepted by all.
#pragma once

#include <string>

#include "args.h"
#include "io/cones.h"

namespace bdflat::cli {

// Help lines of the cone options (each ends with '\n'), for a command's --help.
extern const char* const kConeOptionsHelp;

// Adds --cones FILE, --cones-format, --cones-tolerance and the three --cones-* flags.
void add_cone_options(ArgSpec* spec);

// Fills *options from the parsed arguments. Returns "" or the usage error: a bad
// --cones-format / --cones-tolerance value, or a --cones-* option without --cones FILE.
[[nodiscard]] std::string read_cone_options(const Args& args, io::ConeReadOptions* options);

}  // namespace bdflat::cli
