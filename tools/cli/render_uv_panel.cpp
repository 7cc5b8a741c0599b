// The UV panel: every triangle of the layout filled with its distortion color on the
// paper's scale [CLW16 §9.1], seams (magenta) and boundary (black) on top, cones marked at
// every UV copy of their vertex.
#include <algorithm>
#include <cstdint>

#include "render_panels.h"

namespace bdflat::cli {

void draw_uv_panel(cairo_t* cr,
                   const RenderInput& in,
                   const std::vector<double>& values,
                   Measure measure,
                   const PanelBox& box) {
  const mesh::Mesh& m = in.mesh;
  std::vector<std::array<double, 2>> used;
  for (const mesh::Tri& t : m.face_uvs) {
    for (mesh::Index i : t) used.push_back(m.uvs[static_cast<size_t>(i)]);
  }
  const BoxFit fit = fit_to_box(used, box);
  std::vector<std::array<double, 2>> px(m.uvs.size());
  for (size_t i = 0; i < m.uvs.size(); ++i) px[i] = fit.map(m.uvs[i][0], m.uvs[i][1]);
  auto corners = [&](size_t f) {
    const mesh::Tri& t = m.face_uvs[f];
    return std::array<std::array<double, 2>, 3>{px[static_cast<size_t>(t[0])],
                                                px[static_cast<size_t>(t[1])],
                                                px[static_cast<size_t>(t[2])]};
  };
  // Filled without antialiasing: neighbouring triangles meet without hairline cracks.
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  for (size_t f = 0; f < m.faces.size(); ++f) {
    triangle_path(cr, corners(f));
    const Rgb c = measure_color(values[f], measure);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_fill(cr);
  }
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  if (m.faces.size() <= 4000) {  // triangle edges, when they are few enough to be seen
    cairo_set_source_rgba(cr, 0, 0, 0, 0.25);
    cairo_set_line_width(cr, 0.5);
    for (size_t f = 0; f < m.faces.size(); ++f) {
      triangle_path(cr, corners(f));
      cairo_stroke(cr);
    }
  }
  const double unit = std::max(1.0, box.w / 600);
  for (const auto& [list, color] : {std::pair{&in.seam_halfedges, kSeamColor},
                                    std::pair{&in.boundary_halfedges, kBoundaryColor}}) {
    for (mesh::Index h : *list) {
      const auto c = corners(static_cast<size_t>(mesh::halfedge_face(h)));
      const auto k = static_cast<size_t>(mesh::halfedge_corner(h));
      stroke_line(cr, c[(k + 1) % 3], c[(k + 2) % 3], color, 1.2 * unit);
    }
  }
  const std::vector<double> cone_angle = cone_angles(in);
  std::vector<uint8_t> drawn(m.uvs.size(), 0);
  for (size_t f = 0; f < m.faces.size(); ++f) {
    for (size_t k = 0; k < 3; ++k) {
      const double angle = cone_angle[static_cast<size_t>(m.faces[f][k])];
      const auto vt = static_cast<size_t>(m.face_uvs[f][k]);
      if (angle < 0 || drawn[vt]) continue;
      drawn[vt] = 1;
      draw_cone_marker(cr, px[vt][0], px[vt][1], 3.0 * unit, angle);
    }
  }
}

}  // namespace bdflat::cli
