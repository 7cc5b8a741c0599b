// SIGINT / SIGTERM for long runs (`param`, `socp`): the first signal asks the run to stop at
// its next safe point (every IPM iteration and SCP step asks the should_stop hooks), so the
// best bounded-distortion metric so far is still laid out and reported; a second signal ends
// the process at once (exit 128 + signal) — unless outputs are being written, in which case
// it ends right after them, so no half-written file is ever left behind.
#pragma once

namespace bdflat::cli {

// Installs the handlers for the lifetime of the object (restores the previous ones after).
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
};

// Marks the writing of outputs: a second signal meanwhile takes effect when it ends.
class OutputScope {
 public:
  OutputScope();
  ~OutputScope();
  OutputScope(const OutputScope&) = delete;
  OutputScope& operator=(const OutputScope&) = delete;
};

[[nodiscard]] bool interrupted() noexcept;            // a first signal arrived
[[nodiscard]] int interrupt_signal() noexcept;        // its number, 0 if none
[[nodiscard]] int interrupt_exit_code() noexcept;     // 128 + signal (130 SIGINT, 143 SIGTERM)
[[nodiscard]] const char* interrupt_name() noexcept;  // "SIGINT", "SIGTERM" or ""

}  // namespace bdflat::cli
