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

// An output option that may name the same file as an input option: the command reads that
// input whole before it writes any output, and the writers replace a file by a rename, so
// the input is never read half overwritten (param --save-metric M --initial-metric M
// continues a run in place).
struct InPlace {
  const char* output;
  const char* input;
};

// The message if the path of an output flag of `outputs` is the same file as an input (a
// positional argument or the path of an option of `inputs`) or as another output, which the
// run would overwrite; "" if none is. The pairs of `in_place` are allowed.
std::string clashing_output(const Args& a,
                            std::initializer_list<const char*> outputs,
                            std::initializer_list<const char*> inputs,
                            std::initializer_list<InPlace> in_place = {});

}  // namespace bdflat::cli
