// What every subcommand prints on a usage error or a failure: one line on stderr, so the
// message is the last thing on the screen (the help is a separate `--help`).
//   bdflat param: -o OUT.obj is required (see 'bdflat param --help')   -> exit 2
//   bdflat param: mesh.obj:12: face 3: vertex index 9 out of range      -> exit 1
#pragma once

#include <string>

#include "kernels/expected.h"

namespace bdflat::cli {

inline constexpr int kExitUsage = 2;    // bad command line
inline constexpr int kExitFailure = 1;  // bad input, not flat, a failed stage

// Prints "bdflat COMMAND: MESSAGE (see 'bdflat COMMAND --help')"; returns kExitUsage.
int usage_error(const std::string& command, const std::string& message);

// Prints "bdflat COMMAND: MESSAGE" with newlines of MESSAGE folded into spaces; returns
// kExitFailure.
int failure(const std::string& command, const std::string& message);

// The message of an error from a stage that worked on the mesh read from MESH_PATH (the
// pipeline, cone placement): a kInvalidMesh one (a sliver face) is about the file, so it is
// prefixed "MESH_PATH: " as the readers' messages are; any other is returned as it is.
std::string mesh_error_message(const std::string& mesh_path, const Error& e);

}  // namespace bdflat::cli
