// Progress of a batch run on stderr: on a terminal one status line refreshed in place
// (models done / running / failed, elapsed, ETA from the finished ones) with a line per
// finished model scrolling above it; otherwise one plain line per finished model; nothing
// with quiet.
#pragma once

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace bdflat::cli {

enum class ProgressMode { kTerminal, kLines, kQuiet };
const char* to_string(ProgressMode m) noexcept;

class BatchProgress {
 public:
  // total: models this run will run; skipped: models already in the table (not run).
  BatchProgress(ProgressMode mode, int total, int skipped, int jobs, std::FILE* out = stderr);
  // The plan: how many run, how many are already in the table, children and threads.
  void started(int threads);
  void finished(const nlohmann::json& row);  // a model ended (its row)
  void tick(int running);                    // refresh the status line (terminal only)
  void done();                               // end the status line

 private:
  [[nodiscard]] std::string status_line(int running) const;
  ProgressMode mode_;
  int total_, skipped_, jobs_;
  int finished_ = 0, failed_ = 0;
  double finished_seconds_ = 0;  // sum of wall_s of the finished models
  int running_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::FILE* out_;
};

// "1h02m", "5m03s", "12s".
std::string format_duration(double seconds);

}  // namespace bdflat::cli
