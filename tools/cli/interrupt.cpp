// Signal handling of interrupt.h. The handler only touches lock-free atomics and calls
// _exit, both async-signal-safe.
#include "interrupt.h"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace bdflat::cli {
namespace {

std::atomic<int> g_first{0};     // the first signal's number
std::atomic<int> g_deferred{0};  // a second signal that arrived while writing
std::atomic<bool> g_writing{false};
struct sigaction g_old_int {};
struct sigaction g_old_term {};

void on_signal(int sig) {
  int expected = 0;
  if (g_first.compare_exchange_strong(expected, sig)) return;  // first: stop softly
  if (g_writing.load()) {
    g_deferred.store(sig);
    return;
  }
  _exit(128 + sig);
}

}  // namespace

InterruptScope::InterruptScope() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
}

InterruptScope::~InterruptScope() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
}

OutputScope::OutputScope() { g_writing.store(true); }

OutputScope::~OutputScope() {
  g_writing.store(false);
  if (const int sig = g_deferred.load(); sig != 0) _exit(128 + sig);
}

bool interrupted() noexcept { return g_first.load() != 0; }
int interrupt_signal() noexcept { return g_first.load(); }
int interrupt_exit_code() noexcept { return 128 + g_first.load(); }
const char* interrupt_name() noexcept {
  switch (g_first.load()) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "";
  }
}

}  // namespace bdflat::cli
