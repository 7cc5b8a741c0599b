// Loading a UV map for rendering (see render_input.h).
#include "render_input.h"

#include <cmath>

#include "io/read_mesh.h"

namespace bdflat::cli {
namespace {

double corner_angle(const mesh::Vec2& p, const mesh::Vec2& q, const mesh::Vec2& r) {
  // Angle at p of the UV triangle p, q, r (unsigned).
  const double ax = q[0] - p[0], ay = q[1] - p[1];
  const double bx = r[0] - p[0], by = r[1] - p[1];
  return std::atan2(std::abs(ax * by - ay * bx), ax * bx + ay * by);
}

}  // namespace

void find_seams_and_cones(RenderInput* in) {
  const mesh::Topology& t = in->topology;
  const mesh::Mesh& m = in->mesh;
  auto uv_at = [&](mesh::Index h, int offset) {  // vt of the corner (k + offset) % 3 of h's face
    const auto f = static_cast<size_t>(mesh::halfedge_face(h));
    return m.face_uvs[f][static_cast<size_t>((mesh::halfedge_corner(h) + offset) % 3)];
  };
  in->seam_halfedges.clear();
  in->boundary_halfedges.clear();
  in->num_seam_edges = 0;
  for (mesh::Index e = 0; e < t.num_edges; ++e) {
    const auto& hh = t.edge_halfedges[static_cast<size_t>(e)];
    if (hh[1] == mesh::kInvalid) {
      in->boundary_halfedges.push_back(hh[0]);
      continue;
    }
    // h runs tail (corner k+1) -> head (corner k+2); its twin runs head -> tail.
    if (uv_at(hh[0], 1) != uv_at(hh[1], 2) || uv_at(hh[0], 2) != uv_at(hh[1], 1)) {
      in->seam_halfedges.push_back(hh[0]);
      in->seam_halfedges.push_back(hh[1]);
      ++in->num_seam_edges;
    }
  }
  std::vector<double> angle_sum(static_cast<size_t>(t.num_vertices), 0.0);
  for (size_t f = 0; f < m.faces.size(); ++f) {
    for (size_t k = 0; k < 3; ++k) {
      const mesh::Vec2& p = m.uvs[static_cast<size_t>(m.face_uvs[f][k])];
      const mesh::Vec2& q = m.uvs[static_cast<size_t>(m.face_uvs[f][(k + 1) % 3])];
      const mesh::Vec2& r = m.uvs[static_cast<size_t>(m.face_uvs[f][(k + 2) % 3])];
      angle_sum[static_cast<size_t>(m.faces[f][k])] += corner_angle(p, q, r);
    }
  }
  in->cones.clear();
  const double two_pi = 2 * std::acos(-1.0);
  for (mesh::Index v = 0; v < t.num_vertices; ++v) {
    const auto vs = static_cast<size_t>(v);
    if (t.vertex_on_boundary[vs] || !t.vertex_referenced[vs]) continue;
    if (std::abs(angle_sum[vs] - two_pi) > kConeAngleTolerance) {
      in->cones.push_back({v, angle_sum[vs]});
    }
  }
  in->num_flips = 0;
  for (const FaceDistortion& d : in->distortion) in->num_flips += d.valid() ? 0 : 1;
}

Expected<RenderInput> load_render_input(const std::string& uv_obj,
                                        const std::optional<std::string>& mesh_path) {
  auto loaded = io::load_mesh(uv_obj);
  if (!loaded) return loaded.error();
  RenderInput in;
  in.mesh = std::move(loaded->mesh);
  in.topology = std::move(loaded->topology);
  if (in.mesh.face_uvs.size() != in.mesh.faces.size() || in.mesh.uvs.empty()) {
    return make_error(ErrorCode::kInvalidArgument,
                      uv_obj + ": no UV map (expected 'vt' lines and faces 'f v/vt v/vt v/vt')");
  }
  if (mesh_path) {
    auto original = io::read_mesh(*mesh_path);
    if (!original) return original.error();
    if (original->positions.size() != in.mesh.positions.size() ||
        original->faces != in.mesh.faces) {
      return make_error(ErrorCode::kInvalidArgument,
                        *mesh_path + ": not the mesh of " + uv_obj + " (" +
                            std::to_string(original->positions.size()) + " vertices, " +
                            std::to_string(original->faces.size()) + " faces vs " +
                            std::to_string(in.mesh.positions.size()) + ", " +
                            std::to_string(in.mesh.faces.size()) + ")");
    }
    in.mesh.positions = std::move(original->positions);
  }
  in.distortion = mesh_distortion(in.mesh);
  find_seams_and_cones(&in);
  return in;
}

}  // namespace bdflat::cli
