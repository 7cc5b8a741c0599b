// The panels of a distortion picture, drawn with Cairo into boxes of one surface: the UV
// layout colored by distortion with seams and cones, the 3D surface with a checkerboard
// through the UVs, the color bar and the histogram. Used by render_picture.cpp only.
#pragma once

#include <cairo.h>

#include <array>
#include <string>
#include <vector>

#include "render_colormap.h"
#include "render_histogram.h"
#include "render_input.h"

namespace bdflat::cli {

struct PanelBox {
  double x = 0, y = 0, w = 0, h = 0;  // device units (pixels for PNG, points for SVG)
};

// Colors shared by the panels and the legend.
inline constexpr Rgb kSeamColor{0.85, 0.0, 0.85};  // magenta: not on the distortion scale
inline constexpr Rgb kBoundaryColor{0.0, 0.0, 0.0};

// Uniform scale of a point set's bounding box into a box (94% of its shorter side),
// centred, y up.
struct BoxFit {
  double scale = 1, span = 1;  // span: the longer side of the point set's bounding box
  double cx = 0, cy = 0, mx = 0, my = 0;
  [[nodiscard]] std::array<double, 2> map(double x, double y) const {
    return {cx + (x - mx) * scale, cy - (y - my) * scale};
  }
};
BoxFit fit_to_box(const std::vector<std::array<double, 2>>& points, const PanelBox& box);

void triangle_path(cairo_t* cr, const std::array<std::array<double, 2>, 3>& corners);
void stroke_line(cairo_t* cr,
                 const std::array<double, 2>& a,
                 const std::array<double, 2>& b,
                 const Rgb& color,
                 double width);
// Per vertex: its UV angle sum if it is a cone, else -1.
std::vector<double> cone_angles(const RenderInput& in);

// values: the measure per face (same order as the mesh faces).
void draw_uv_panel(cairo_t* cr,
                   const RenderInput& in,
                   const std::vector<double>& values,
                   Measure measure,
                   const PanelBox& box);
void draw_surface_panel(cairo_t* cr, const RenderInput& in, const PanelBox& box);
void draw_color_bar(cairo_t* cr, Measure measure, const PanelBox& box);
void draw_histogram(cairo_t* cr, const Histogram& hist, Measure measure, const PanelBox& box);

// A cone marker: white disk for angle < 2pi (positive curvature), black for > 2pi.
void draw_cone_marker(cairo_t* cr, double x, double y, double radius, double angle);

// Text with its baseline at y; anchor 0 puts its left end at x, 0.5 its middle, 1 its right.
void draw_text(
    cairo_t* cr, double x, double y, const std::string& text, double size, double anchor);

}  // namespace bdflat::cli
