// Drawing primitives shared by the picture's panels: fitting a point set into a box,
// triangle paths, lines, cone markers, text (Cairo's toy font API, "sans-serif" through
// fontconfig).
#include <algorithm>
#include <cmath>
#include <limits>

#include "render_panels.h"

namespace bdflat::cli {

BoxFit fit_to_box(const std::vector<std::array<double, 2>>& points, const PanelBox& box) {
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  for (const auto& p : points) {
    for (size_t c = 0; c < 2; ++c) {
      lo[c] = std::min(lo[c], p[c]);
      hi[c] = std::max(hi[c], p[c]);
    }
  }
  BoxFit f;
  if (points.empty()) return f;
  f.span = std::max({hi[0] - lo[0], hi[1] - lo[1], 1e-300});
  f.scale = 0.94 * std::min(box.w, box.h) / f.span;
  f.cx = box.x + 0.5 * box.w;
  f.cy = box.y + 0.5 * box.h;
  f.mx = 0.5 * (lo[0] + hi[0]);
  f.my = 0.5 * (lo[1] + hi[1]);
  return f;
}

void triangle_path(cairo_t* cr, const std::array<std::array<double, 2>, 3>& corners) {
  cairo_new_path(cr);
  cairo_move_to(cr, corners[0][0], corners[0][1]);
  cairo_line_to(cr, corners[1][0], corners[1][1]);
  cairo_line_to(cr, corners[2][0], corners[2][1]);
  cairo_close_path(cr);
}

void stroke_line(cairo_t* cr,
                 const std::array<double, 2>& a,
                 const std::array<double, 2>& b,
                 const Rgb& color,
                 double width) {
  cairo_set_source_rgb(cr, color[0], color[1], color[2]);
  cairo_set_line_width(cr, width);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_move_to(cr, a[0], a[1]);
  cairo_line_to(cr, b[0], b[1]);
  cairo_stroke(cr);
}

std::vector<double> cone_angles(const RenderInput& in) {
  std::vector<double> angle(in.mesh.positions.size(), -1.0);
  for (const RenderCone& c : in.cones) angle[static_cast<size_t>(c.vertex)] = c.angle;
  return angle;
}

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

void draw_text(
    cairo_t* cr, double x, double y, const std::string& text, double size, double anchor) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  cairo_move_to(cr, x - ext.x_bearing - anchor * ext.width, y);
  cairo_show_text(cr, text.c_str());
}

}  // namespace bdflat::cli
