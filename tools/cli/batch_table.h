// The results table of a batch directory DIR. Rows are appended (and flushed) to
// DIR/results.jsonl by an unsharded run, to DIR/shards/<I>-of-<N>.jsonl by shard I of N;
// a model's current row is its last one (latest finished_at, then file order). From the
// current rows: DIR/results.csv, the compacted DIR/results.jsonl (one row per model) and
// DIR/summary.md, each written to a temporary file and renamed into place.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kernels/expected.h"

namespace bdflat::cli {

// DIR/results.jsonl, or DIR/shards/I-of-N.jsonl for shard I of N (count > 0).
std::string rows_file(const std::string& dir, int shard_index, int shard_count);

// Appends one row as a JSON line and flushes it to disk (fsync).
Status append_row(const std::string& path, const nlohmann::json& row);

struct RowSet {
  std::map<std::string, nlohmann::json> current;  // name -> its last row
  std::vector<std::string> warnings;              // unparsable lines (e.g. a torn last line)
};
// Reads DIR/results.jsonl and DIR/shards/*.jsonl (missing files are empty).
RowSet read_rows(const std::string& dir);

// Writes `text` to path via path.tmp.<pid> + rename.
Status write_atomically(const std::string& path, const std::string& text);

// results.csv (header = row_columns()), compacted results.jsonl when `compact_jsonl`, and
// summary.md, rows in name order.
Status write_tables(const std::string& dir, const RowSet& rows, bool compact_jsonl);

}  // namespace bdflat::cli
