// What every subcommand prints on a usage error or a failure: one line on stderr, so the
// message is the last thing on the screen (the help is a separate `--help`).
//   bdflat param: -o OUT.obj is required (see 'bdflat param --help')   -> exit 2
//   bdflat param: mesh.obj:12: face 3: vertex index 9 out of range      -> exit 1
#pragma once

#include <string>

namespace bdflat::cli {

inline constexpr int kExitUsage = 2;    // bad command line
inline constexpr int kExitFailure = 1;  // bad input, not flat, a failed stage

// Prints "bdflat COMMAND: MESSAGE (see 'bdflat COMMAND --help')"; returns kExitUsage.
int usage_error(const std::string& command, const std::string& message);

// Prints "bdflat COMMAND: MESSAGE" with newlines of MESSAGE folded into spaces; returns
// kExitFailure.
int failure(const std::string& command, const std::string& message);

}  // namespace bdflat::cli
