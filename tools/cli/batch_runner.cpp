// The batch loop (see batch_runner.h).
#include "batch_runner.h"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>

#include "batch_process.h"
#include "batch_row.h"
#include "render_input.h"
#include "render_picture.h"

namespace bdflat::cli {
namespace fs = std::filesystem;
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
void on_stop_signal(int sig) { g_stop_signal = sig; }

constexpr double kKillAfterTermS = 10;  // SIGKILL if a child ignores SIGTERM this long

using Clock = std::chrono::steady_clock;

struct Running {
  ModelSpec model;
  JobPaths paths;
  pid_t pid = 0;
  Clock::time_point start;
  std::optional<Clock::time_point> term_sent;
  bool killed_for_time = false;
};

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ms));
  return out;
}

std::string host_name() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) {
      if (line.size() > 300) line = line.substr(0, 297) + "...";
      return line;
    }
  }
  return "";
}

std::optional<nlohmann::json> read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

std::string not_flat_path(const std::string& obj) {
  return obj.substr(0, obj.size() - 4) + ".not_flat.obj";
}

// Stale files of an earlier run of the model would be taken for this run's.
void remove_outputs(const JobPaths& p) {
  std::error_code ec;
  for (const std::string& f : {p.output, not_flat_path(p.output), p.report, p.thumbnail}) {
    fs::remove(f, ec);
  }
  fs::create_directories(fs::path(p.output).parent_path(), ec);
  fs::create_directories(fs::path(p.thumbnail).parent_path(), ec);
}

class Loop {
 public:
  Loop(const Plan& plan, const RunnerSettings& s)
      : plan_(plan),
        s_(s),
        progress_(s.progress, static_cast<int>(plan.run.size()), plan.skipped, s.jobs),
        rows_path_(rows_file(s.dir, s.shard_index, s.shard_count)),
        host_(host_name()),
        shard_(s.shard_count > 0
                   ? std::to_string(s.shard_index) + "/" + std::to_string(s.shard_count)
                   : "") {}

  Expected<RunnerOutcome> run() {
    size_t next = 0;
    bool forwarded = false;
    auto last_tick = Clock::now() - std::chrono::seconds(10);
    progress_.started(s_.options.threads);
    while ((next < plan_.run.size() && g_stop_signal == 0) || !running_.empty()) {
      while (g_stop_signal == 0 && running_.size() < static_cast<size_t>(s_.jobs) &&
             next < plan_.run.size()) {
        if (auto st = start(plan_.run[next++]); !st) return st.error();
      }
      if (g_stop_signal != 0 && !forwarded) {
        forwarded = true;
        out_.interrupted = true;
        out_.stop_signal = static_cast<int>(g_stop_signal);
        for (Running& r : running_) {
          signal_child(r.pid, SIGTERM);
          r.term_sent = Clock::now();
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      for (size_t i = 0; i < running_.size();) {
        if (auto e = reap_child(running_[i].pid, false)) {
          Running r = std::move(running_[i]);
          running_.erase(running_.begin() + static_cast<long>(i));
          if (auto st = finish(r, *e); !st) return st.error();
          continue;
        }
        enforce_deadline(&running_[i]);
        ++i;
      }
      if (Clock::now() - last_tick >= std::chrono::seconds(1)) {
        progress_.tick(static_cast<int>(running_.size()));
        last_tick = Clock::now();
      }
    }
    progress_.done();
    return out_;
  }

 private:
  Status start(const ModelSpec& m) {
    Running r;
    r.model = m;
    r.paths = job_paths(s_.dir, m);
    remove_outputs(r.paths);
    r.start = Clock::now();
    auto pid = spawn_child(param_command(s_.exe, m, s_.options, r.paths), r.paths.log);
    if (!pid) {
      // Not a model's failure (no log file, no fork): the batch cannot go on.
      return pid.error();
    }
    r.pid = *pid;
    running_.push_back(std::move(r));
    return ok();
  }

  void enforce_deadline(Running* r) {
    const auto now = Clock::now();
    if (r->term_sent) {
      if (now - *r->term_sent > std::chrono::duration<double>(kKillAfterTermS)) {
        signal_child(r->pid, SIGKILL);
      }
      return;
    }
    if (!s_.options.time_limit_s) return;
    const std::chrono::duration<double> el = now - r->start;
    if (el.count() > *s_.options.time_limit_s + s_.options.kill_grace_s) {
      signal_child(r->pid, SIGTERM);
      r->term_sent = now;
      r->killed_for_time = true;
    }
  }

  Status finish(const Running& r, const ChildExit& e) {
    // Stopped by our SIGTERM: no row, a rerun runs it again. (A child that ended on its
    // own while the batch was stopping keeps its row.)
    if (out_.interrupted && !r.killed_for_time && !e.exited) return ok();
    RunFacts f;
    f.exit = e;
    f.wall_s = std::chrono::duration<double>(Clock::now() - r.start).count();
    f.killed_for_time = r.killed_for_time;
    f.host = host_;
    f.shard = shard_;
    f.finished_at = utc_now();
    f.log_first_line = first_line(r.paths.log);
    std::optional<nlohmann::json> report = read_json(r.paths.report);
    std::optional<nlohmann::json> info;
    // Topology for rows whose report lacks it (none written, or an input-error report), from
    // `bdflat info` (not for a pipe or device, which the child may already have drained or
    // may block on).
    const bool has_topology =
        report && report->contains("input") && (*report)["input"].contains("faces");
    if (!has_topology && fs::is_regular_file(r.model.mesh)) {
      const std::string info_path = r.paths.log.substr(0, r.paths.log.size() - 4) + ".info.json";
      if (auto ie = run_to_file({s_.exe, "info", r.model.mesh, "--json"}, info_path, 60);
          ie && ie->exited) {
        info = read_json(info_path);
      }
    }
    nlohmann::json row = make_row(r.model, s_.options, r.paths, f, report, info);
    if (s_.thumbnails && row["output"].is_string() &&
        fs::exists(row["output"].get<std::string>())) {
      row["thumbnail"] = thumbnail(row["output"].get<std::string>(), r);
    }
    if (auto st = append_row(rows_path_, row); !st) return st;
    ++out_.ran;
    const std::string status = row["status"].get<std::string>();
    if (status == "flat") {
      ++out_.flat;
    } else if (status == "not_flat") {
      ++out_.not_flat;
    } else {
      ++out_.error;
    }
    if (s_.shard_count == 0) {
      const RowSet rows = read_rows(s_.dir);
      if (auto st = write_tables(s_.dir, rows, false); !st) return st;
    }
    progress_.finished(row);
    return ok();
  }

  nlohmann::json thumbnail(const std::string& obj, const Running& r) {
    auto in = load_render_input(obj, std::nullopt);
    RenderSettings rs;
    rs.size_px = s_.thumbnail_px;
    rs.title = r.model.name;
    if (in) {
      auto sum = render_picture(*in, rs, r.paths.thumbnail);
      if (sum) return r.paths.thumbnail;
      std::fprintf(stderr, "bdflat batch: %s: thumbnail: %s\n", r.model.name.c_str(),
                   sum.error().message.c_str());
    } else {
      std::fprintf(stderr, "bdflat batch: %s: thumbnail: %s\n", r.model.name.c_str(),
                   in.error().message.c_str());
    }
    return nullptr;
  }

  const Plan& plan_;
  const RunnerSettings& s_;
  BatchProgress progress_;
  std::string rows_path_;
  std::string host_;
  std::string shard_;
  std::vector<Running> running_;
  RunnerOutcome out_;
};

}  // namespace

Status RunnerSettings::validate() const {
  if (auto st = options.validate(); !st) return st;
  auto bad = [](const std::string& what) { return make_error(ErrorCode::kInvalidArgument, what); };
  if (jobs < 1 || jobs > 1024) return bad("jobs must be in [1, 1024]");
  if (shard_count < 0 || (shard_count > 0 && (shard_index < 1 || shard_index > shard_count)) ||
      (shard_count == 0 && shard_index != 0)) {
    return bad("shard must be I/N with 1 <= I <= N");
  }
  if (thumbnail_px < 200 || thumbnail_px > 8000) return bad("thumbnail_px must be in [200, 8000]");
  for (const std::string& r : retry) {
    if (r != "flat" && r != "not_flat" && r != "error") {
      return bad("retry takes flat, not_flat, error (got '" + r + "')");
    }
  }
  return ok();
}

Plan plan_runs(const std::vector<ModelSpec>& models,
               const RowSet& rows,
               const BatchOptions& options,
               const std::set<std::string>& retry) {
  Plan p;
  for (const ModelSpec& m : models) {
    auto it = rows.current.find(m.name);
    if (it != rows.current.end()) {
      const nlohmann::json& row = it->second;
      const bool same = row.value("settings_hash", std::string()) == settings_hash(m, options) &&
                        row.value("mesh", std::string()) == m.mesh;
      if (same && retry.count(row.value("status", std::string("error"))) == 0) {
        ++p.skipped;
        continue;
      }
    }
    p.run.push_back(m);
  }
  return p;
}

Expected<RunnerOutcome> run_batch(const Plan& plan, const RunnerSettings& settings) {
  std::error_code ec;
  fs::create_directories(settings.dir + "/models", ec);
  if (ec) return make_error(ErrorCode::kIo, settings.dir + ": cannot create: " + ec.message());
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {
  }, old_term{};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  Loop loop(plan, settings);
  auto out = loop.run();
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  return out;
}

}  // namespace bdflat::cli
