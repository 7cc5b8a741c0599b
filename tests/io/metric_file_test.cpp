// Metric files (io/metric_file.h): an exact write/read round trip on a real mesh, either
// vertex order per line, comments, and one test per bad input (another mesh's header, a
// non-edge, duplicate / missing edge, malformed line, non-finite / non-positive value,
// broken triangle inequality), each error naming file:line.
#include "io/metric_file.h"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include "io/read_mesh.h"
#include "support/test_data.h"

namespace bdflat::io {
namespace {

using test::kData;

struct Grid {
  LoadedMesh m;
  Eigen::VectorXd e;  // squared 3D lengths, computed here from the positions
  Grid() {
    auto loaded = load_mesh(kData + "/grid_disk.obj");
    REQUIRE_MESSAGE(loaded.has_value(), (loaded ? "" : loaded.error().message));
    m = std::move(*loaded);
    const mesh::Topology& t = m.topology;
    e.resize(t.num_edges);
    for (mesh::Index i = 0; i < t.num_edges; ++i) {
      const auto& ev = t.edge_vertices[static_cast<size_t>(i)];
      const auto& a = m.mesh.positions[static_cast<size_t>(ev[0])];
      const auto& b = m.mesh.positions[static_cast<size_t>(ev[1])];
      double s = 0;
      for (int k = 0; k < 3; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
      e[i] = s * (1.0 + 1e-3 * std::sin(1.0 + i));  // not a round number: full digits matter
    }
  }
  const mesh::Topology& topo() const { return m.topology; }
  // The file text with line `line` (1-based, the header is line 1) replaced by `with`
  // (or removed if `with` is "-").
  std::string edited(int line, const std::string& with) const {
    std::istringstream in(format_metric(topo(), e));
    std::string out, l;
    for (int n = 1; std::getline(in, l); ++n) {
      if (n == line) {
        if (with != "-") out += with + "\n";
      } else {
        out += l + "\n";
      }
    }
    return out;
  }
  std::string err(const std::string& text, ErrorCode code) const {
    auto r = parse_metric(text, "m.metric", topo());
    REQUIRE_FALSE(r.has_value());
    CHECK(r.error().code == code);
    return r.error().message;
  }
};

}  // namespace

TEST_CASE("io.metric_round_trip_is_exact") {
  Grid g;
  const std::string path =
      (std::filesystem::temp_directory_path() / "bdflat_metric_round_trip.metric").string();
  REQUIRE(write_metric(path, g.topo(), g.e));
  auto back = read_metric(path, g.topo());
  REQUIRE_MESSAGE(back.has_value(), (back ? "" : back.error().message));
  REQUIRE(back->size() == g.e.size());
  for (Eigen::Index i = 0; i < g.e.size(); ++i) CHECK((*back)[i] == g.e[i]);  // bit-exact
  std::filesystem::remove(path);
  // One line per edge after the header, with the mesh's vertex pair.
  const std::string text = format_metric(g.topo(), g.e);
  CHECK(std::count(text.begin(), text.end(), '\n') == g.topo().num_edges + 1);
  CHECK(text.rfind("# bdflat metric vertices " + std::to_string(g.topo().num_vertices), 0) == 0);
}

TEST_CASE("io.metric_accepts_reversed_pairs_any_order_and_comments") {
  Grid g;
  std::string text = "# a comment\n\n";
  for (mesh::Index i = g.topo().num_edges - 1; i >= 0; --i) {  // reversed order, pairs swapped
    const auto& ev = g.topo().edge_vertices[static_cast<size_t>(i)];
    char buf[96];
    std::snprintf(buf, sizeof buf, "%d %d %.17g  # edge\n", ev[1], ev[0], g.e[i]);
    text += buf;
  }
  auto r = parse_metric(text, "m.metric", g.topo());
  REQUIRE_MESSAGE(r.has_value(), (r ? "" : r.error().message));
  CHECK((*r - g.e).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("io.metric_rejects_another_mesh") {
  Grid g;
  const auto& t = g.topo();
  const std::string hdr = "# bdflat metric vertices " + std::to_string(t.num_vertices + 1) +
                          " faces " + std::to_string(t.num_faces) + " edges " +
                          std::to_string(t.num_edges);
  const std::string m = g.err(g.edited(1, hdr), ErrorCode::kInvalidArgument);
  CHECK(m.find("m.metric:1:") != std::string::npos);
  CHECK(m.find("another mesh") != std::string::npos);
  // A pair that is not an edge (0 and the last vertex are not adjacent on the grid).
  const std::string ne = g.err(g.edited(2, "0 " + std::to_string(t.num_vertices - 1) + " 1.0"),
                               ErrorCode::kInvalidArgument);
  CHECK(ne.find("m.metric:2:") != std::string::npos);
  CHECK(ne.find("not an edge of the mesh") != std::string::npos);
  CHECK(g.err(g.edited(2, "-1 0 1.0"), ErrorCode::kInvalidArgument).find("not an edge") !=
        std::string::npos);
}

TEST_CASE("io.metric_rejects_missing_and_duplicate_edges") {
  Grid g;
  const auto& ev = g.topo().edge_vertices[0];
  const std::string miss = g.err(g.edited(2, "-"), ErrorCode::kInvalidArgument);
  CHECK(miss.find("edge (" + std::to_string(ev[0]) + ", " + std::to_string(ev[1]) +
                  ") of the mesh is missing") != std::string::npos);
  // Line 3 repeats the edge of line 2.
  const std::string dup = g.err(
      g.edited(3, std::to_string(ev[1]) + " " + std::to_string(ev[0]) + " 2.0"), ErrorCode::kParse);
  CHECK(dup.find("m.metric:3:") != std::string::npos);
  CHECK(dup.find("given twice (first on line 2)") != std::string::npos);
}

TEST_CASE("io.metric_rejects_bad_values_and_lines") {
  Grid g;
  const auto& ev = g.topo().edge_vertices[0];
  const std::string pair = std::to_string(ev[0]) + " " + std::to_string(ev[1]) + " ";
  for (const char* v : {"0", "-1e-3", "nan", "inf"}) {
    CAPTURE(v);
    const std::string m = g.err(g.edited(2, pair + v), ErrorCode::kParse);
    CHECK(m.find("m.metric:2:") != std::string::npos);
    CHECK(m.find("must be finite and > 0") != std::string::npos);
  }
  CHECK(g.err(g.edited(2, pair + "abc"), ErrorCode::kParse).find("non-numeric length 'abc'") !=
        std::string::npos);
  CHECK(g.err(g.edited(2, pair), ErrorCode::kParse).find("2 columns") != std::string::npos);
  CHECK(g.err(g.edited(2, pair + "1 2"), ErrorCode::kParse).find("4 columns") != std::string::npos);
  CHECK(g.err(g.edited(2, "x 1 1.0"), ErrorCode::kParse).find("not an integer: 'x'") !=
        std::string::npos);
  const std::string bad_hdr =
      g.err(g.edited(1, "# bdflat metric vertices x faces 1 edges 1"), ErrorCode::kParse);
  CHECK(bad_hdr.find("malformed header") != std::string::npos);
}

TEST_CASE("io.metric_rejects_broken_triangle_inequality") {
  Grid g;
  // Edge 0 made as long as the two other edges of its first face together (degenerate).
  const auto& t = g.topo();
  const mesh::Index h0 = t.edge_halfedges[0][0];
  const auto& fe = t.face_edges[static_cast<size_t>(h0 / 3)];
  double others = 0;
  for (int k = 0; k < 3; ++k) {
    if (fe[static_cast<size_t>(k)] != 0) others += std::sqrt(g.e[fe[static_cast<size_t>(k)]]);
  }
  const auto& ev = t.edge_vertices[0];
  char buf[96];
  std::snprintf(buf, sizeof buf, "%d %d %.17g", ev[0], ev[1], 1.01 * others * others);
  const std::string m = g.err(g.edited(2, buf), ErrorCode::kInvalidArgument);
  CHECK(m.find("breaks the triangle inequality") != std::string::npos);
  CHECK(m.find("face " + std::to_string(h0 / 3)) != std::string::npos);
  CHECK(m.find("m.metric:") == 0);
}

}  // namespace bdflat::io
