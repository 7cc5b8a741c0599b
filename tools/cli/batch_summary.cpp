// Batch summary in Markdown (see batch_summary.h).
#include "batch_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>
#include <sstream>

namespace bdflat::cli {
namespace {

using nlohmann::json;

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string str(const json& row, const char* key) {
  auto it = row.find(key);
  if (it == row.end() || it->is_null()) return "";
  if (it->is_string()) return it->get<std::string>();
  return it->dump();
}

bool has_number(const json& row, const char* key) {
  auto it = row.find(key);
  return it != row.end() && it->is_number();
}

double number(const json& row, const char* key) { return row.at(key).get<double>(); }

std::string num_cell(const json& row, const char* key, const char* f) {
  return has_number(row, key) ? fmt(f, number(row, key)) : "-";
}

// Markdown-safe one-line text for table cells.
std::string cell(std::string s) {
  for (char& c : s) {
    if (c == '|' || c == '\n' || c == '\r') c = ' ';
  }
  if (s.size() > 120) s = s.substr(0, 117) + "...";
  return s;
}

std::string stats_line(const std::vector<double>& v, const char* f) {
  if (v.empty()) return "none";
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  return "median " + fmt(f, quantile(v, 0.5)) + ", mean " + fmt(f, mean) + ", min " +
         fmt(f, *std::min_element(v.begin(), v.end())) + ", max " +
         fmt(f, *std::max_element(v.begin(), v.end())) + " (" + std::to_string(v.size()) +
         " models)";
}

// A one-row Markdown histogram over bucket upper bounds (the last bucket is open).
std::string bucket_table(const std::vector<double>& v,
                         const std::vector<double>& uppers,
                         const std::vector<std::string>& labels,
                         const std::string& what) {
  std::vector<int> count(labels.size(), 0);
  for (double x : v) {
    size_t b = 0;
    while (b < uppers.size() && x > uppers[b]) ++b;
    ++count[b];
  }
  std::ostringstream s;
  s << "| " << what << " |";
  for (const std::string& l : labels) s << " " << l << " |";
  s << "\n|---|";
  for (size_t i = 0; i < labels.size(); ++i) s << "---:|";
  s << "\n| models |";
  for (int c : count) s << " " << c << " |";
  s << "\n";
  return s.str();
}

void by_status(std::ostringstream& s, const std::vector<json>& rows) {
  s << "\n## Models by status\n";
  for (const char* status : {"flat", "not_flat", "error"}) {
    std::vector<const json*> list;
    for (const json& r : rows) {
      if (str(r, "status") == status) list.push_back(&r);
    }
    s << "\n**" << status << "** (" << list.size() << ")";
    if (list.empty()) {
      s << "\n";
      continue;
    }
    if (std::string(status) == "flat") {
      s << ": ";
      for (size_t i = 0; i < list.size(); ++i) s << (i ? ", " : "") << str(*list[i], "name");
      s << "\n";
      continue;
    }
    s << "\n\n";
    for (const json* r : list) {
      s << "* " << str(*r, "name") << ": " << cell(str(*r, "stop_reason")) << " — "
        << cell(str(*r, "message")) << "\n";
    }
  }
}

void model_table(std::ostringstream& s, const std::vector<json>& rows, const std::string& dir) {
  s << "\n## Models\n\n"
    << "| picture | model | faces | genus | loops | cones | status | stop reason | finisher | SCP "
       "it "
       "| IPM it | seconds | peak MB | max √τ | mean √τ | max k | flips |\n"
    << "|---|---|---:|---:|---:|---:|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const json& r : rows) {
    std::string pic = "-";
    const std::string thumb = str(r, "thumbnail");
    if (!thumb.empty()) {
      const std::string rel = std::filesystem::path(thumb).lexically_relative(dir).string();
      pic = "[<img src=\"" + rel + "\" width=\"160\">](" + rel + ")";
    }
    s << "| " << pic << " | " << cell(str(r, "name")) << " | " << num_cell(r, "faces", "%.0f")
      << " | " << num_cell(r, "genus", "%.0f") << " | " << num_cell(r, "boundary_loops", "%.0f")
      << " | " << num_cell(r, "num_cones", "%.0f") << " | " << str(r, "status") << " | "
      << cell(str(r, "stop_reason")) << " | " << cell(str(r, "finisher")) << " | "
      << num_cell(r, "scp_iterations", "%.0f") << " | " << num_cell(r, "ipm_iterations", "%.0f")
      << " | " << num_cell(r, "wall_s", "%.1f") << " | " << num_cell(r, "peak_memory_mb", "%.0f")
      << " | " << num_cell(r, "max_sqrt_tau", "%.4g") << " | "
      << num_cell(r, "mean_sqrt_tau", "%.4g") << " | " << num_cell(r, "max_k", "%.3g") << " | "
      << num_cell(r, "flips", "%.0f") << " |\n";
  }
}

}  // namespace

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::string summary_markdown(const std::vector<json>& rows, const std::string& dir) {
  std::map<std::string, int> count;
  std::map<std::string, int> variants;
  std::vector<double> iters_all, iters_flat, wall, memory, tau_flat, k_flat, mean_tau_flat;
  for (const json& r : rows) {
    const std::string status = str(r, "status");
    ++count[status];
    ++variants[str(r, "variant")];
    const bool flat = status == "flat";
    if (has_number(r, "scp_iterations")) {
      iters_all.push_back(number(r, "scp_iterations"));
      if (flat) iters_flat.push_back(number(r, "scp_iterations"));
    }
    if (has_number(r, "wall_s")) wall.push_back(number(r, "wall_s"));
    if (has_number(r, "peak_memory_mb")) memory.push_back(number(r, "peak_memory_mb"));
    if (flat && has_number(r, "max_sqrt_tau")) tau_flat.push_back(number(r, "max_sqrt_tau"));
    if (flat && has_number(r, "mean_sqrt_tau")) {
      mean_tau_flat.push_back(number(r, "mean_sqrt_tau"));
    }
    if (flat && has_number(r, "max_k")) k_flat.push_back(number(r, "max_k"));
  }
  std::ostringstream s;
  s << "# Batch summary\n\n" << rows.size() << " models";
  s << " (variant";
  for (const auto& [v, n] : variants) s << " " << (v.empty() ? "?" : v) << ": " << n;
  s << "): **" << count["flat"] << " flat**, " << count["not_flat"] << " not flat, "
    << count["error"] << " error.\n";
  s << "\n## SCP iterations ([CLW16 §9.2, Figure 9])\n\n"
    << "* models that ran SCP (flat or not): " << stats_line(iters_all, "%.1f") << "\n"
    << "* flat models: " << stats_line(iters_flat, "%.1f") << "\n\n"
    << bucket_table(
           iters_all, {5, 10, 15, 20, 30, 50, 100, 499},
           {"1-5", "6-10", "11-15", "16-20", "21-30", "31-50", "51-100", "101-499", "≥500"},
           "SCP iterations");
  const double total = std::accumulate(wall.begin(), wall.end(), 0.0);
  s << "\n## Time and memory\n\n"
    << "* wall seconds per model: " << stats_line(wall, "%.1f") << "; sum " << fmt("%.0f", total)
    << " s\n";
  if (!wall.empty()) s << "* 90th percentile: " << fmt("%.1f", quantile(wall, 0.9)) << " s\n";
  s << "* peak memory (MiB): " << stats_line(memory, "%.0f") << "\n\n"
    << bucket_table(wall, {1, 10, 60, 300, 1800},
                    {"≤1 s", "1-10 s", "10-60 s", "1-5 min", "5-30 min", ">30 min"}, "wall time");
  s << "\n## Distortion of the flat results\n\n"
    << "* max √τ: " << stats_line(tau_flat, "%.4g") << "\n"
    << "* area-mean √τ: " << stats_line(mean_tau_flat, "%.4g") << "\n"
    << "* max k: " << stats_line(k_flat, "%.3g") << "\n";
  by_status(s, rows);
  model_table(s, rows, dir);
  return s.str();
}

}  // namespace bdflat::cli
