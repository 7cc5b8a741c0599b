// read_mesh(): extension dispatch; load_mesh(): read + validate + topology.
#include "io/read_mesh.h"

#include <algorithm>
#include <cctype>

#include "io/text_scan.h"

namespace bdflat::io {

namespace {
std::string lower_extension(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}
}  // namespace

Expected<mesh::Mesh> read_mesh(const std::string& path,
                               const ReadOptions& options,
                               SourceMap* map) {
  const std::string ext = lower_extension(path);
  if (ext != ".obj" && ext != ".off" && ext != ".ply") {
    return make_error(ErrorCode::kInvalidArgument,
                      path + ": unknown mesh format '" + ext + "' (expected .obj, .off or .ply)");
  }
  auto bytes = detail::read_file(path);
  if (!bytes) return bytes.error();
  if (ext == ".obj") return parse_obj(*bytes, path, options, map);
  if (ext == ".off") return parse_off(*bytes, path, options, map);
  return parse_ply(*bytes, path, options, map);
}

Expected<LoadedMesh> load_mesh(const std::string& path, const ReadOptions& options) {
  SourceMap map;
  auto m = read_mesh(path, options, &map);
  if (!m) return m.error();
  LoadedMesh out;
  out.mesh = std::move(m).value();
  mesh::TopologyIssue issue;
  auto topo = mesh::build_topology(out.mesh, options.topology, &out.mesh.warnings, &issue);
  if (!topo) {
    size_t line = 0;
    if (issue.face != mesh::kInvalid && static_cast<size_t>(issue.face) < map.face_line.size()) {
      line = map.face_line[static_cast<size_t>(issue.face)];
    } else if (issue.vertex != mesh::kInvalid &&
               static_cast<size_t>(issue.vertex) < map.vertex_line.size()) {
      line = map.vertex_line[static_cast<size_t>(issue.vertex)];
    }
    const std::string where = line != 0 ? path + ":" + std::to_string(line) + ": " : path + ": ";
    return make_error(topo.error().code, where + topo.error().message);
  }
  out.topology = std::move(topo).value();
  return out;
}

}  // namespace bdflat::io
