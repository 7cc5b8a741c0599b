// Color bar and area-weighted histogram under the panels [CLW16 §9.1 figure style].
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render_panels.h"

namespace bdflat::cli {
namespace {

std::string tick_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

const char* measure_symbol(Measure m) {
  switch (m) {
    case Measure::kSqrtTau:
      return "\u221A\u03C4";  // √τ
    case Measure::kK:
      return "k";
  }
  return "?";
}

}  // namespace

void draw_color_bar(cairo_t* cr, Measure measure, const PanelBox& box) {
  const MeasureScale sc = measure_scale(measure);
  const double font = std::max(9.0, box.h * 0.16);
  const double bar_y = box.y + font * 1.6, bar_h = std::max(6.0, box.h * 0.25);
  const double x0 = box.x + box.w * 0.08, w = box.w * 0.84;
  const int steps = 128;
  for (int i = 0; i < steps; ++i) {
    const Rgb c = colormap((i + 0.5) / steps);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_rectangle(cr, x0 + w * i / steps, bar_y, w / steps + 0.5, bar_h);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x0, bar_y, w, bar_h);
  cairo_stroke(cr);
  const int ticks = measure == Measure::kSqrtTau ? 3 : 4;
  for (int i = 0; i <= ticks; ++i) {
    const double v = sc.no_distortion + (sc.saturated - sc.no_distortion) * i / ticks;
    const double x = x0 + w * i / ticks;
    cairo_move_to(cr, x, bar_y + bar_h);
    cairo_line_to(cr, x, bar_y + bar_h + 4);
    cairo_stroke(cr);
    draw_text(cr, x, bar_y + bar_h + 4 + font, (i == ticks ? "\u2265" : "") + tick_label(v), font,
              0.5);
  }
  draw_text(cr, x0, box.y + font * 1.2,
            std::string(measure_symbol(measure)) + " (dark blue: none, red: high)", font, 0.0);
  // Key of the marks, one after the other.
  const double ky = bar_y + bar_h + 4 + font * 2.6;
  const double r = std::max(3.0, font * 0.35);
  double x = x0;
  auto label = [&](const std::string& text) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    draw_text(cr, x, ky, text, font, 0.0);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, text.c_str(), &ext);
    x += ext.x_advance + 2.5 * r;
  };
  draw_cone_marker(cr, x + r, ky - r * 0.8, r, 0.0);
  x += 2.8 * r;
  label("cone < 2\u03C0");
  draw_cone_marker(cr, x + r, ky - r * 0.8, r, 10.0);
  x += 2.8 * r;
  label("cone > 2\u03C0");
  cairo_set_source_rgb(cr, kSeamColor[0], kSeamColor[1], kSeamColor[2]);
  cairo_set_line_width(cr, 2);
  cairo_move_to(cr, x, ky - r * 0.8);
  cairo_line_to(cr, x + 4 * r, ky - r * 0.8);
  cairo_stroke(cr);
  x += 5 * r;
  label("seam");
}

void draw_histogram(cairo_t* cr, const Histogram& hist, Measure measure, const PanelBox& box) {
  const double font = std::max(9.0, box.h * 0.16);
  const double x0 = box.x + box.w * 0.1, w = box.w * 0.82;
  const double y_top = box.y + font * 1.6, y_base = box.y + box.h - font * 1.6;
  const double fmax =
      std::max(1e-12, *std::max_element(hist.fraction.begin(), hist.fraction.end()));
  const size_t bins = hist.fraction.size();
  for (size_t i = 0; i < bins; ++i) {
    const double centre =
        hist.lo + (hist.hi - hist.lo) * (static_cast<double>(i) + 0.5) / static_cast<double>(bins);
    const Rgb c = measure_color(centre, measure);
    const double hgt = (y_base - y_top) * hist.fraction[i] / fmax;
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_rectangle(cr, x0 + w * static_cast<double>(i) / static_cast<double>(bins), y_base - hgt,
                    w / static_cast<double>(bins), hgt);
    cairo_fill_preserve(cr);
    cairo_set_source_rgba(cr, 0, 0, 0, 0.6);
    cairo_set_line_width(cr, 0.5);
    cairo_stroke(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_move_to(cr, x0, y_top);
  cairo_line_to(cr, x0, y_base);
  cairo_line_to(cr, x0 + w, y_base);
  cairo_stroke(cr);
  const int ticks = 4;
  for (int i = 0; i <= ticks; ++i) {
    const double v = hist.lo + (hist.hi - hist.lo) * i / ticks;
    const double x = x0 + w * i / ticks;
    cairo_move_to(cr, x, y_base);
    cairo_line_to(cr, x, y_base + 4);
    cairo_stroke(cr);
    draw_text(cr, x, y_base + 4 + font, tick_label(v), font, 0.5);
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100 * fmax);
  draw_text(cr, x0 - 4, y_top + font * 0.5, buf, font, 1.0);
  std::string caption = std::string("area-weighted histogram of ") + measure_symbol(measure);
  if (hist.above > 0) {
    std::snprintf(buf, sizeof buf, "; %.1f%% \u2265 %g (last bin)", 100 * hist.above, hist.hi);
    caption += buf;
  }
  // Smaller type rather than a caption cut off at the picture's edge.
  cairo_set_font_size(cr, font);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, caption.c_str(), &ext);
  const double cx = box.x + 0.03 * box.w, room = 0.94 * box.w;
  const double caption_font = ext.x_advance > room ? font * room / ext.x_advance : font;
  draw_text(cr, cx, box.y + font * 1.2, caption, caption_font, 0.0);
}

}  // namespace bdflat::cli
