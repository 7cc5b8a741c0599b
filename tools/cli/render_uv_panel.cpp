// The UV panel: every triangle of the layout filled with its distortion color on the
// paper's scale [CLW16 §9.1], seams (magenta) and boundary (black) on top, cones marked.
#include <algorithm>
#include <cmath>
#include <limits>

#include "render_panels.h"

namespace bdflat::cli {

void draw_cone_marker(cairo_t* cr, double x, double y, double radius, double angle) {
  const bool positive_curvature = angle < 2 * std::acos(-1.0);
  cairo_new_path(cr);
  cairo_arc(cr, x, y, radius, 0, 2 * std::acos(-1.0));
  if (positive_curvature) {
    cairo_set_source_rgb(cr, 1, 1, 1);
  } else {
    cairo_set_source_rgb(cr, 0, 0, 0);
  }
  cairo_fill_preserve(cr);
  if (positive_curvature) {
    cairo_set_source_rgb(cr, 0, 0, 0);
  } else {
    cairo_set_source_rgb(cr, 1, 1, 1);
  }
  cairo_set_line_width(cr, std::max(1.0, radius / 3));
  cairo_stroke(cr);
}

void draw_uv_panel(cairo_t* cr,
                   const RenderInput& in,
                   const std::vector<double>& values,
                   Measure measure,
                   const PanelBox& box) {
  const mesh::Mesh& m = in.mesh;
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  for (const mesh::Tri& t : m.face_uvs) {
    for (mesh::Index i : t) {
      for (size_t c = 0; c < 2; ++c) {
        lo[c] = std::min(lo[c], m.uvs[static_cast<size_t>(i)][c]);
        hi[c] = std::max(hi[c], m.uvs[static_cast<size_t>(i)][c]);
      }
    }
  }
  const double span = std::max({hi[0] - lo[0], hi[1] - lo[1], 1e-300});
  const double s = 0.94 * std::min(box.w, box.h) / span;
  const double cx = box.x + 0.5 * box.w, cy = box.y + 0.5 * box.h;
  const double mu = 0.5 * (lo[0] + hi[0]), mv = 0.5 * (lo[1] + hi[1]);
  auto px = [&](mesh::Index vt) {
    const mesh::Vec2& q = m.uvs[static_cast<size_t>(vt)];
    return std::array<double, 2>{cx + (q[0] - mu) * s, cy - (q[1] - mv) * s};  // v up
  };
  // Filled without antialiasing: neighbouring triangles then meet without hairline cracks.
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  for (size_t f = 0; f < m.faces.size(); ++f) {
    const mesh::Tri& t = m.face_uvs[f];
    cairo_new_path(cr);
    for (size_t k = 0; k < 3; ++k) {
      const auto p = px(t[k]);
      if (k == 0) {
        cairo_move_to(cr, p[0], p[1]);
      } else {
        cairo_line_to(cr, p[0], p[1]);
      }
    }
    cairo_close_path(cr);
    const Rgb c = measure_color(values[f], measure);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_fill(cr);
  }
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  // Triangle edges when they are few enough to be seen.
  if (m.faces.size() <= 4000) {
    cairo_set_source_rgba(cr, 0, 0, 0, 0.25);
    cairo_set_line_width(cr, 0.5);
    for (const mesh::Tri& t : m.face_uvs) {
      const auto a = px(t[0]), b = px(t[1]), c = px(t[2]);
      cairo_move_to(cr, a[0], a[1]);
      cairo_line_to(cr, b[0], b[1]);
      cairo_line_to(cr, c[0], c[1]);
      cairo_close_path(cr);
    }
    cairo_stroke(cr);
  }
  auto stroke_halfedges = [&](const std::vector<mesh::Index>& hs, const Rgb& color, double width) {
    cairo_set_source_rgb(cr, color[0], color[1], color[2]);
    cairo_set_line_width(cr, width);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (mesh::Index h : hs) {
      const mesh::Tri& t = m.face_uvs[static_cast<size_t>(mesh::halfedge_face(h))];
      const auto k = static_cast<size_t>(mesh::halfedge_corner(h));
      const auto a = px(t[(k + 1) % 3]), b = px(t[(k + 2) % 3]);
      cairo_move_to(cr, a[0], a[1]);
      cairo_line_to(cr, b[0], b[1]);
    }
    cairo_stroke(cr);
  };
  const double unit = std::max(1.0, box.w / 600);
  stroke_halfedges(in.seam_halfedges, kSeamColor, 1.2 * unit);
  stroke_halfedges(in.boundary_halfedges, kBoundaryColor, 1.2 * unit);
  // Every UV copy of a cone vertex.
  std::vector<double> cone_angle(m.positions.size(), -1.0);
  for (const RenderCone& c : in.cones) cone_angle[static_cast<size_t>(c.vertex)] = c.angle;
  std::vector<uint8_t> drawn(m.uvs.size(), 0);
  for (size_t f = 0; f < m.faces.size(); ++f) {
    for (size_t k = 0; k < 3; ++k) {
      const double angle = cone_angle[static_cast<size_t>(m.faces[f][k])];
      const auto vt = static_cast<size_t>(m.face_uvs[f][k]);
      if (angle < 0 || drawn[vt]) continue;
      drawn[vt] = 1;
      const auto p = px(m.face_uvs[f][k]);
      draw_cone_marker(cr, p[0], p[1], 3.0 * unit, angle);
    }
  }
}

}  // namespace bdflat::cli
