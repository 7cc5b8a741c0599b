// Mesh readers: OBJ, OFF (ASCII) and PLY (ASCII / binary little / big endian), our
// own parsers so every error names the file and line (byte offset and element index
// for binary PLY). Triangles only; a polygon face is an error, not triangulated.
// load_mesh() = read_mesh() + mesh::build_topology(), errors prefixed by the path.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "kernels/expected.h"
#include "mesh/mesh.h"
#include "mesh/topology.h"

namespace bdflat::io {

struct ReadOptions {
  // Fan-triangulate faces with more than 3 vertices (v0 v_k v_k+1), with a warning in
  // Mesh::warnings. Off by default: a polygon face is an error naming file and line.
  bool triangulate_polygons = false;
  mesh::TopologyOptions topology;  // used by load_mesh()
};

// Where each vertex / triangle came from: its 1-based line in a text file (OBJ, OFF,
// ASCII PLY), so later validation errors can name the line. Empty for binary PLY.
struct SourceMap {
  std::vector<size_t> vertex_line;
  std::vector<size_t> face_line;  // per triangle (a triangulated polygon repeats its line)
};

// Dispatches on the (case-insensitive) extension .obj / .off / .ply. Errors:
// kIo (unreadable), kParse (malformed, "path:line: what"), kInvalidArgument (extension).
Expected<mesh::Mesh> read_mesh(const std::string& path,
                               const ReadOptions& options = ReadOptions{},
                               SourceMap* map = nullptr);

// The format parsers on in-memory text; `source` names the input in messages and is
// stored in Mesh::source.
Expected<mesh::Mesh> parse_obj(std::string_view text,
                               const std::string& source,
                               const ReadOptions& options = ReadOptions{},
                               SourceMap* map = nullptr);
Expected<mesh::Mesh> parse_off(std::string_view text,
                               const std::string& source,
                               const ReadOptions& options = ReadOptions{},
                               SourceMap* map = nullptr);
Expected<mesh::Mesh> parse_ply(std::string_view bytes,
                               const std::string& source,
                               const ReadOptions& options = ReadOptions{},
                               SourceMap* map = nullptr);

struct LoadedMesh {
  mesh::Mesh mesh;          // warnings of reading and of build_topology in mesh.warnings
  mesh::Topology topology;  // validated connectivity
};

// read_mesh + build_topology; topology errors read "path:line: <what>" (the line of the
// face or vertex to blame; "path: <what>" for binary PLY).
Expected<LoadedMesh> load_mesh(const std::string& path, const ReadOptions& options = ReadOptions{});

}  // namespace bdflat::io
