// Metric file reader / writer (io/metric_file.h). Reading: header counts, then per line the
// edge lookup (v0, v1 in either order), the number checks, duplicates; then missing edges and
// the triangle inequality per face, each error with the file line it comes from.
#include "io/metric_file.h"

#include <cmath>
#include <cstdio>
#include <unordered_map>
#include <vector>

#include "io/output_path.h"
#include "io/text_scan.h"

namespace bdflat::io {
namespace {

using detail::quote;
using mesh::Index;

Error metric_error(const std::string& source, size_t line, const std::string& what) {
  return detail::error_at(ErrorCode::kParse, source, line, what);
}

uint64_t edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
}

// `# bdflat metric vertices N faces F edges E`: the counts must match topo.
Status check_header(std::string_view line,
                    const std::string& source,
                    size_t at,
                    const mesh::Topology& topo) {
  std::vector<std::string_view> tok;
  detail::split_tokens(line.substr(1), &tok);
  if (tok.size() != 8 || tok[0] != "bdflat" || tok[1] != "metric") return ok();  // a comment
  const std::pair<std::string_view, int64_t> want[] = {
      {"vertices", topo.num_vertices}, {"faces", topo.num_faces}, {"edges", topo.num_edges}};
  for (size_t k = 0; k < 3; ++k) {
    int64_t n = -1;
    if (tok[2 + 2 * k] != want[k].first || !detail::parse_int(tok[3 + 2 * k], &n)) {
      return metric_error(source, at,
                          "malformed header (expected '# bdflat metric vertices N "
                          "faces F edges E')");
    }
    if (n != want[k].second) {
      return make_error(ErrorCode::kInvalidArgument,
                        source + ":" + std::to_string(at) + ": metric of another mesh: " +
                            std::to_string(n) + " " + std::string(want[k].first) +
                            ", the mesh has " + std::to_string(want[k].second));
    }
  }
  return ok();
}

// One `v0 v1 l2` line into e / line_of (0 = not seen yet).
Status parse_line(const std::vector<std::string_view>& tok,
                  const std::string& source,
                  size_t at,
                  const std::unordered_map<uint64_t, Index>& edge_of,
                  Eigen::VectorXd* e,
                  std::vector<size_t>* line_of) {
  if (tok.size() != 3) {
    return metric_error(source, at,
                        std::to_string(tok.size()) + " columns (expected 'v0 v1 squared_length')");
  }
  int64_t v0 = 0, v1 = 0;
  double l2 = 0.0;
  if (!detail::parse_int(tok[0], &v0) || !detail::parse_int(tok[1], &v1)) {
    return metric_error(source, at,
                        "vertex index is not an integer: " +
                            quote(detail::parse_int(tok[0], &v0) ? tok[1] : tok[0]));
  }
  const auto it = v0 >= 0 && v1 >= 0 && v0 <= INT32_MAX && v1 <= INT32_MAX
                      ? edge_of.find(edge_key(static_cast<Index>(v0), static_cast<Index>(v1)))
                      : edge_of.end();
  std::string pair = std::to_string(v0);  // "(v0, v1)", built without a literal-first concat
  pair.insert(0, 1, '(');
  pair += ", ";
  pair += std::to_string(v1);
  pair += ')';
  if (it == edge_of.end()) {
    return make_error(ErrorCode::kInvalidArgument, source + ":" + std::to_string(at) + ": " + pair +
                                                       " is not an edge of the mesh " +
                                                       "(a metric of another mesh?)");
  }
  if (!detail::parse_double(tok[2], &l2)) {
    return metric_error(source, at, "edge " + pair + ": non-numeric length " + quote(tok[2]));
  }
  if (!std::isfinite(l2) || !(l2 > 0.0)) {
    return metric_error(
        source, at,
        "edge " + pair + ": squared length " + std::string(tok[2]) + " (must be finite and > 0)");
  }
  const auto ei = static_cast<size_t>(it->second);
  if ((*line_of)[ei] != 0) {
    return metric_error(
        source, at,
        "edge " + pair + " given twice (first on line " + std::to_string((*line_of)[ei]) + ")");
  }
  (*e)[it->second] = l2;
  (*line_of)[ei] = at;
  return ok();
}

// Strict triangle inequality with lengths √e on every face (same test as a valid metric).
Status check_faces(const mesh::Topology& topo,
                   const Eigen::VectorXd& e,
                   const std::vector<size_t>& line_of,
                   const std::string& source) {
  for (Index f = 0; f < topo.num_faces; ++f) {
    const auto& fe = topo.face_edges[static_cast<size_t>(f)];
    const double a = std::sqrt(e[fe[0]]), b = std::sqrt(e[fe[1]]), c = std::sqrt(e[fe[2]]);
    if (a < b + c && b < a + c && c < a + b) continue;
    std::string lines;
    for (int k = 0; k < 3; ++k) {
      if (k > 0) lines += ", ";
      lines += std::to_string(line_of[static_cast<size_t>(fe[k])]);
    }
    return make_error(ErrorCode::kInvalidArgument,
                      source + ":" + std::to_string(line_of[static_cast<size_t>(fe[0])]) +
                          ": face " + std::to_string(f) +
                          " breaks the triangle inequality (its edges are on lines " + lines + ")");
  }
  return ok();
}

}  // namespace

std::string format_metric(const mesh::Topology& topo, const Eigen::VectorXd& e) {
  std::string out = "# bdflat metric vertices " + std::to_string(topo.num_vertices) + " faces " +
                    std::to_string(topo.num_faces) + " edges " + std::to_string(topo.num_edges) +
                    "\n";
  char buf[80];
  for (Index i = 0; i < topo.num_edges; ++i) {
    const auto& ev = topo.edge_vertices[static_cast<size_t>(i)];
    std::snprintf(buf, sizeof buf, "%d %d %.17g\n", ev[0], ev[1], e[i]);
    out += buf;
  }
  return out;
}

Status write_metric(const std::string& path, const mesh::Topology& topo, const Eigen::VectorXd& e) {
  if (e.size() != topo.num_edges) {
    return make_error(ErrorCode::kInvalidArgument, path + ": " + std::to_string(e.size()) +
                                                       " values for " +
                                                       std::to_string(topo.num_edges) + " edges");
  }
  return write_text_file(path, format_metric(topo, e), "metric");
}

Expected<Eigen::VectorXd> parse_metric(std::string_view text,
                                       const std::string& source,
                                       const mesh::Topology& topo) {
  std::unordered_map<uint64_t, Index> edge_of;
  edge_of.reserve(static_cast<size_t>(topo.num_edges));
  for (Index i = 0; i < topo.num_edges; ++i) {
    const auto& ev = topo.edge_vertices[static_cast<size_t>(i)];
    edge_of.emplace(edge_key(ev[0], ev[1]), i);
  }
  Eigen::VectorXd e = Eigen::VectorXd::Zero(topo.num_edges);
  std::vector<size_t> line_of(static_cast<size_t>(topo.num_edges), 0);
  detail::LineCursor cur(text);
  std::string_view line;
  std::vector<std::string_view> tok;
  while (cur.next(&line)) {
    const size_t first = line.find_first_not_of(" \t");
    if (first != std::string_view::npos && line[first] == '#') {
      if (auto st = check_header(line.substr(first), source, cur.line_number(), topo); !st) {
        return st.error();
      }
      continue;
    }
    detail::split_tokens(line, &tok);
    if (tok.empty()) continue;
    if (auto st = parse_line(tok, source, cur.line_number(), edge_of, &e, &line_of); !st) {
      return detail::note_truncation(st.error(), text, cur);
    }
  }
  for (Index i = 0; i < topo.num_edges; ++i) {
    if (line_of[static_cast<size_t>(i)] != 0) continue;
    const auto& ev = topo.edge_vertices[static_cast<size_t>(i)];
    return make_error(ErrorCode::kInvalidArgument,
                      source + ":" + std::to_string(cur.line_number()) + ": edge (" +
                          std::to_string(ev[0]) + ", " + std::to_string(ev[1]) +
                          ") of the mesh is missing (the file ends here)");
  }
  if (auto st = check_faces(topo, e, line_of, source); !st) return st.error();
  return e;
}

Expected<Eigen::VectorXd> read_metric(const std::string& path, const mesh::Topology& topo) {
  auto text = detail::read_file(path);
  if (!text) return text.error();
  return parse_metric(*text, path, topo);
}

}  // namespace bdflat::io
