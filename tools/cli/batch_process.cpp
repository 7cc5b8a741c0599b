// fork/exec children with a log file and wait4 rusage (see batch_process.h).
#include "batch_process.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <thread>

namespace bdflat::cli {
namespace {

// In the child between fork and exec: only async-signal-safe calls.
// Signals are blocked across fork(), so no handler of the parent runs in the child before
// the dispositions are reset here.
[[noreturn]] void exec_child(const std::vector<char*>& argv,
                             int out_fd,
                             int err_fd,
                             pid_t parent,
                             const sigset_t& old_mask) {
  for (int sig = 1; sig < NSIG; ++sig) signal(sig, SIG_DFL);
  sigprocmask(SIG_SETMASK, &old_mask, nullptr);
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(127);  // the batch died before prctl took effect
  setpgid(0, 0);
  const int null_fd = open("/dev/null", O_RDONLY);
  if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
  dup2(out_fd, STDOUT_FILENO);
  dup2(err_fd, STDERR_FILENO);
  execv(argv[0], argv.data());
  const char msg[] = "bdflat batch: exec failed\n";
  [[maybe_unused]] ssize_t w = write(STDERR_FILENO, msg, sizeof msg - 1);
  _exit(127);
}

Expected<pid_t> spawn_with_fds(const std::vector<std::string>& argv, int out_fd, int err_fd) {
  std::vector<char*> cargv;
  cargv.reserve(argv.size() + 1);
  for (const std::string& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  const pid_t parent = getpid();
  sigset_t all, old_mask;
  sigfillset(&all);
  sigprocmask(SIG_BLOCK, &all, &old_mask);
  const pid_t pid = fork();
  if (pid == 0) exec_child(cargv, out_fd, err_fd, parent, old_mask);
  const int fork_errno = errno;
  if (pid > 0) setpgid(pid, pid);  // also here, so the group exists before we signal it
  sigprocmask(SIG_SETMASK, &old_mask, nullptr);
  if (pid < 0) return make_error(ErrorCode::kIo, std::string("fork: ") + std::strerror(fork_errno));
  return pid;
}

}  // namespace

Expected<pid_t> spawn_child(const std::vector<std::string>& argv, const std::string& log_path) {
  const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return make_error(ErrorCode::kIo,
                      log_path + ": cannot create the log: " + std::strerror(errno));
  }
  auto pid = spawn_with_fds(argv, fd, fd);
  close(fd);
  return pid;
}

std::optional<ChildExit> reap_child(pid_t pid, bool block) {
  int status = 0;
  struct rusage ru {};
  pid_t r = 0;
  do {
    r = wait4(pid, &status, block ? 0 : WNOHANG, &ru);
  } while (r < 0 && errno == EINTR);
  if (r <= 0) return std::nullopt;
  ChildExit e;
  e.exited = WIFEXITED(status);
  e.exit_code = e.exited ? WEXITSTATUS(status) : -1;
  e.term_signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  e.peak_rss_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;  // Linux: KiB
  return e;
}

void signal_child(pid_t pid, int sig) {
  if (kill(-pid, sig) != 0) kill(pid, sig);
}

std::string signal_name(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  const char* desc = strsignal(sig);
  std::string s = abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(sig);
  if (desc) s += std::string(" (") + desc + ")";
  return s;
}

std::optional<ChildExit> run_to_file(const std::vector<std::string>& argv,
                                     const std::string& out_path,
                                     double timeout_s) {
  const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (out < 0) return std::nullopt;
  const int err = open("/dev/null", O_WRONLY | O_CLOEXEC);
  auto pid = spawn_with_fds(argv, out, err >= 0 ? err : out);
  close(out);
  if (err >= 0) close(err);
  if (!pid) return std::nullopt;
  const auto start = std::chrono::steady_clock::now();
  while (true) {
    if (auto e = reap_child(*pid, false)) return e;
    const std::chrono::duration<double> el = std::chrono::steady_clock::now() - start;
    if (el.count() > timeout_s) {
      signal_child(*pid, SIGKILL);
      reap_child(*pid, true);
      return std::nullopt;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace bdflat::cli
