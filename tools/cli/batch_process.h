// Child processes of a batch run (POSIX fork/exec): each in its own process group, stdin
// from /dev/null, stdout and stderr appended to a log file, killed with the batch if the
// batch dies (PR_SET_PDEATHSIG). Exit status and peak memory (ru_maxrss) from wait4().
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

#include "kernels/expected.h"

namespace bdflat::cli {

struct ChildExit {
  bool exited = false;  // normal exit: exit_code is valid; else killed by term_signal
  int exit_code = -1;
  int term_signal = 0;
  double peak_rss_mb = 0;  // ru_maxrss of the child (MiB)
};

// Starts argv[0] with argv; the log file is truncated first. Errors: kIo (log file, fork).
Expected<pid_t> spawn_child(const std::vector<std::string>& argv, const std::string& log_path);

// Reaps `pid` if it has ended (blocking when `block`); nullopt while it runs.
std::optional<ChildExit> reap_child(pid_t pid, bool block);

// SIGTERM / SIGKILL to the child's process group.
void signal_child(pid_t pid, int sig);

// "SIGSEGV (Segmentation fault)".
std::string signal_name(int sig);

// Runs argv to completion with stdout to `out_path` (stderr to /dev/null), killing it after
// `timeout_s`; returns its exit (nullopt if it could not start or was killed).
std::optional<ChildExit> run_to_file(const std::vector<std::string>& argv,
                                     const std::string& out_path,
                                     double timeout_s);

}  // namespace bdflat::cli
