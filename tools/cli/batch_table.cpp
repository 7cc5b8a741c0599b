// Batch rows on disk (see batch_table.h).
#include "batch_table.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "batch_row.h"
#include "batch_summary.h"

namespace bdflat::cli {
namespace fs = std::filesystem;

std::string rows_file(const std::string& dir, int shard_index, int shard_count) {
  if (shard_count <= 0) return dir + "/results.jsonl";
  return dir + "/shards/" + std::to_string(shard_index) + "-of-" + std::to_string(shard_count) +
         ".jsonl";
}

Status append_row(const std::string& path, const nlohmann::json& row) {
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return make_error(ErrorCode::kIo, path + ": cannot append: " + std::strerror(errno));
  // A batch killed inside a write may have left a torn last line: end it first, so that
  // only that line is lost (read_rows skips it with a warning).
  const off_t size = lseek(fd, 0, SEEK_END);
  char last = '\n';
  if (size > 0 && pread(fd, &last, 1, size - 1) != 1) last = '\n';
  const std::string line = std::string(last == '\n' ? "" : "\n") + row.dump() + "\n";
  // One write() of the whole line: O_APPEND puts it at the end in one piece.
  const ssize_t w = write(fd, line.data(), line.size());
  const bool synced = fsync(fd) == 0;
  close(fd);
  if (w != static_cast<ssize_t>(line.size()) || !synced) {
    return make_error(ErrorCode::kIo, path + ": cannot append a row");
  }
  return ok();
}

namespace {

void read_rows_file(const std::string& path, RowSet* out) {
  std::ifstream in(path);
  if (!in) return;
  std::string line;
  size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::json row = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (!row.is_object() || !row.contains("name") || !row["name"].is_string()) {
      out->warnings.push_back(path + ":" + std::to_string(line_no) + ": not a row, skipped");
      continue;
    }
    const std::string name = row["name"].get<std::string>();
    auto it = out->current.find(name);
    auto stamp = [](const nlohmann::json& r) {
      return r.contains("finished_at") && r["finished_at"].is_string()
                 ? r["finished_at"].get<std::string>()
                 : std::string();
    };
    if (it == out->current.end() || stamp(row) >= stamp(it->second)) {
      out->current[name] = std::move(row);
    }
  }
}

}  // namespace

RowSet read_rows(const std::string& dir) {
  RowSet rows;
  read_rows_file(dir + "/results.jsonl", &rows);
  std::vector<std::string> shards;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir + "/shards", ec)) {
    if (e.path().extension() == ".jsonl") shards.push_back(e.path().string());
  }
  std::sort(shards.begin(), shards.end());
  for (const std::string& s : shards) read_rows_file(s, &rows);
  return rows;
}

Status write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return make_error(ErrorCode::kIo, tmp + ": cannot write");
    f << text;
    f.flush();
    if (!f) {
      std::remove(tmp.c_str());
      return make_error(ErrorCode::kIo, tmp + ": cannot write");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return make_error(ErrorCode::kIo, path + ": cannot rename into place");
  }
  return ok();
}

Status write_tables(const std::string& dir, const RowSet& rows, bool compact_jsonl) {
  std::ostringstream csv;
  const auto& cols = row_columns();
  for (size_t i = 0; i < cols.size(); ++i) csv << (i ? "," : "") << cols[i];
  csv << "\n";
  std::ostringstream jsonl;
  std::vector<nlohmann::json> ordered;
  for (const auto& [name, row] : rows.current) {
    for (size_t i = 0; i < cols.size(); ++i) {
      csv << (i ? "," : "") << csv_field(row.contains(cols[i]) ? row[cols[i]] : nullptr);
    }
    csv << "\n";
    jsonl << row.dump() << "\n";
    ordered.push_back(row);
  }
  if (auto st = write_atomically(dir + "/results.csv", csv.str()); !st) return st;
  if (compact_jsonl) {
    if (auto st = write_atomically(dir + "/results.jsonl", jsonl.str()); !st) return st;
  }
  return write_atomically(dir + "/summary.md", summary_markdown(ordered, dir));
}

}  // namespace bdflat::cli
