// Checks that an output file can be written before a run spends minutes on a result it
// could not save: the directory must exist and be writable, and the path must not be a
// directory, a symbolic link or another non-regular file (a device such as /dev/null, a
// FIFO): those a rename would replace. The writers (uv_obj, metric_file, the reports) write
// atomically through a temporary file next to the output, so this is the same condition they need.
#pragma once

#include <string>

#include "kernels/expected.h"

namespace bdflat::io {

// ErrorCode::kIo "PATH: <what is wrong>" if PATH cannot be created or replaced by the
// atomic writers; ok() otherwise. (A later failure, e.g. a full disk, is still reported by
// the writer itself.)
[[nodiscard]] Status check_output_path(const std::string& path);

// Writes `text` to PATH atomically: PATH.tmp, then a rename over PATH, so a reader never sees
// a partial file and a failed write leaves an existing PATH untouched. `what` names the file
// in the messages ("report", "cones", ...).
[[nodiscard]] Status write_text_file(const std::string& path,
                                     const std::string& text,
                                     const std::string& what);

}  // namespace bdflat::io
