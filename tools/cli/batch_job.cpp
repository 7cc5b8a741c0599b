// Paths, command line and settings hash of one batch model (see batch_job.h).
#include "batch_job.h"

#include <cstdint>
#include <cstdio>

#include "variants/variant.h"

namespace bdflat::cli {

Status BatchOptions::validate() const {
  if (!variants::parse_variant(variant)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "variant must be v1..v5 (got '" + variant + "')");
  }
  if (time_limit_s && !(*time_limit_s > 0)) {
    return make_error(ErrorCode::kInvalidArgument, "time_limit_s must be > 0");
  }
  if (!(kill_grace_s >= 0))
    return make_error(ErrorCode::kInvalidArgument, "kill_grace_s must be >= 0");
  if (threads < 1) return make_error(ErrorCode::kInvalidArgument, "threads must be >= 1");
  return ok();
}

JobPaths job_paths(const std::string& dir, const ModelSpec& model) {
  const std::string base = dir + "/models/" + model.name;
  return {base + ".obj", base + ".json", base + ".log", dir + "/thumbs/" + model.name + ".png"};
}

std::vector<std::string> result_args(const ModelSpec& model, const BatchOptions& options) {
  std::vector<std::string> a;
  if (!model.cones.empty()) {
    a.push_back("--cones");
    a.push_back(model.cones);
    a.insert(a.end(), model.cone_flags.begin(), model.cone_flags.end());
  }
  a.push_back("--variant");
  a.push_back(options.variant);
  if (options.time_limit_s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", *options.time_limit_s);
    a.push_back("--time-limit");
    a.push_back(buf);
  }
  a.insert(a.end(), options.param_args.begin(), options.param_args.end());
  a.insert(a.end(), model.extra_args.begin(), model.extra_args.end());
  return a;
}

std::vector<std::string> param_command(const std::string& exe,
                                       const ModelSpec& model,
                                       const BatchOptions& options,
                                       const JobPaths& paths) {
  std::vector<std::string> cmd{exe, "param", model.mesh};
  const std::vector<std::string> r = result_args(model, options);
  cmd.insert(cmd.end(), r.begin(), r.end());
  const std::vector<std::string> outputs{"-o",
                                         paths.output,
                                         "--report",
                                         paths.report,
                                         "--quiet",
                                         "--threads",
                                         std::to_string(options.threads)};
  cmd.insert(cmd.end(), outputs.begin(), outputs.end());
  return cmd;
}

std::string settings_hash(const ModelSpec& model, const BatchOptions& options) {
  uint64_t h = 14695981039346656037ull;  // FNV-1a 64 offset basis
  auto feed = [&h](const std::string& s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 1099511628211ull;  // FNV prime
    }
    h ^= 0x1f;  // separator, so ("ab", "c") and ("a", "bc") differ
    h *= 1099511628211ull;
  };
  feed(model.mesh);
  for (const std::string& a : result_args(model, options)) feed(a);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string join_args(const std::vector<std::string>& args) {
  std::string s;
  for (const std::string& a : args) {
    if (!s.empty()) s += ' ';
    s += a;
  }
  return s;
}

}  // namespace bdflat::cli
