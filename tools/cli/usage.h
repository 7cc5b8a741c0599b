// What every subcommand prints on a usage error or a failure: one line on stderr, so the
// message is the last thing on the screen (the help is a separate `--help`).
//   bdflat param: -o OUT.obj is required (see 'bdflat param --help')   -> exit 2
//   bdflat param: mesh.obj:12: face 3: vertex index 9 out of range      -> exit 1
#pragma once

#include <initializer_list>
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

// A settings field as its validate() message names it, and the option that sets it.
struct OptionName {
  const char* field;   // e.g. "ipm::Settings.max_iter", or "jobs must" where a bare word
  const char* option;  // e.g. "--max-iter"
};

// A validate() message in the words of the command line: the first occurrence of each field
// of `names` becomes its option ("ipm::Settings.max_iter must be >= 1" -> "--max-iter must be
// >= 1"). The settings structs keep naming their fields (library callers set those).
std::string option_words(std::string message, std::initializer_list<OptionName> names);

// The message of an error from a stage that worked on the mesh read from MESH_PATH (the
// pipeline, cone placement): a kInvalidMesh one (a sliver face) is about the file, so it is
// prefixed "MESH_PATH: " as the readers' messages are; any other is returned as it is.
std::string mesh_error_message(const std::string& mesh_path, const Error& e);

}  // namespace bdflat::cli
