// Batch progress display (see batch_progress.h).
#include "batch_progress.h"

#include <algorithm>
#include <cmath>

namespace bdflat::cli {

const char* to_string(ProgressMode m) noexcept {
  switch (m) {
    case ProgressMode::kTerminal:
      return "terminal";
    case ProgressMode::kLines:
      return "lines";
    case ProgressMode::kQuiet:
      return "quiet";
  }
  return "?";
}

std::string format_duration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  } else if (seconds >= 10) {
    std::snprintf(buf, sizeof buf, "%lds", s);
  } else {
    std::snprintf(buf, sizeof buf, "%.1fs", std::max(0.0, seconds));
  }
  return buf;
}

BatchProgress::BatchProgress(ProgressMode mode, int total, int skipped, int jobs, std::FILE* out)
    : mode_(mode),
      total_(total),
      skipped_(skipped),
      jobs_(std::max(1, jobs)),
      start_(std::chrono::steady_clock::now()),
      out_(out) {}

std::string BatchProgress::status_line(int running) const {
  const std::chrono::duration<double> el = std::chrono::steady_clock::now() - start_;
  std::string eta = "-";
  if (finished_ > 0) {
    const double per_model = finished_seconds_ / finished_;
    const double left = std::max(0, total_ - finished_ - running) + 0.5 * running;
    eta = format_duration(left * per_model / jobs_);
  }
  char buf[256];
  // Short enough for one 80-column line, so that \r redraws it in place.
  std::snprintf(buf, sizeof buf, "[batch] %d/%d done, %d running, %d failed, %s, ETA %s", finished_,
                total_, running, failed_, format_duration(el.count()).c_str(), eta.c_str());
  std::string s = buf;
  if (skipped_ > 0) s += ", " + std::to_string(skipped_) + " skipped";
  return s;
}

void BatchProgress::started(int threads) {
  if (mode_ == ProgressMode::kQuiet) return;
  std::fprintf(out_,
               "[batch] %d models to run, %d skipped (already in the table with the same "
               "settings); %d at once, %d thread%s each\n",
               total_, skipped_, jobs_, threads, threads == 1 ? "" : "s");
  std::fflush(out_);
}

void BatchProgress::finished(const nlohmann::json& row) {
  static const nlohmann::json kNull;
  auto field = [&row](const char* k) -> const nlohmann::json& {
    auto it = row.find(k);
    return it == row.end() ? kNull : *it;
  };
  ++finished_;
  running_ = std::max(0, running_ - 1);
  const std::string status = row.value("status", std::string("error"));
  if (status != "flat") ++failed_;
  const double wall = field("wall_s").is_number() ? field("wall_s").get<double>() : 0.0;
  finished_seconds_ += wall;
  if (mode_ == ProgressMode::kQuiet) return;
  std::string detail;
  if (field("scp_iterations").is_number()) {
    detail += ", " + std::to_string(field("scp_iterations").get<long>()) + " SCP iterations";
  }
  if (field("max_sqrt_tau").is_number()) {
    char buf[48];
    std::snprintf(buf, sizeof buf, ", max sqrt(tau) %.4g", field("max_sqrt_tau").get<double>());
    detail += buf;
  }
  if (status != "flat" && field("message").is_string()) {
    std::string msg = field("message").get<std::string>();
    if (msg.size() > 100) msg = msg.substr(0, 97) + "...";
    detail += " (" + msg + ")";
  }
  char head[64];
  std::snprintf(head, sizeof head, "[batch] %d/%d ", finished_, total_);
  if (mode_ == ProgressMode::kTerminal) std::fputs("\r\033[K", out_);
  std::fprintf(out_, "%s%s: %s in %s%s\n", head, row.value("name", std::string("?")).c_str(),
               status.c_str(), format_duration(wall).c_str(), detail.c_str());
  if (mode_ == ProgressMode::kTerminal) std::fputs(status_line(running_).c_str(), out_);
  std::fflush(out_);
}

void BatchProgress::tick(int running) {
  running_ = running;
  if (mode_ != ProgressMode::kTerminal) return;
  std::fprintf(out_, "\r\033[K%s", status_line(running).c_str());
  std::fflush(out_);
}

void BatchProgress::done() {
  if (mode_ == ProgressMode::kTerminal) {
    std::fprintf(out_, "\r\033[K%s\n", status_line(0).c_str());
  } else if (mode_ == ProgressMode::kLines) {
    std::fprintf(out_, "%s\n", status_line(0).c_str());
  }
  std::fflush(out_);
}

}  // namespace bdflat::cli
