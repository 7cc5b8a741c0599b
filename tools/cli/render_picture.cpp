// Picture layout and output (see render_picture.h): a header line, the UV panel (left) and
// the surface panel (right), the color bar under the UV panel and the histogram under the
// surface panel.
#include "render_picture.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "render_panels.h"

namespace bdflat::cli {
namespace {

std::vector<double> values_of(const RenderInput& in, Measure m, std::vector<double>* weights) {
  std::vector<double> v(in.distortion.size());
  weights->resize(in.distortion.size());
  for (size_t f = 0; f < v.size(); ++f) {
    v[f] = measure_value(in.distortion[f], m);
    (*weights)[f] = in.distortion[f].area_3d;
  }
  return v;
}

void draw_picture(cairo_t* cr,
                  const RenderInput& in,
                  const RenderSettings& s,
                  double width,
                  double height,
                  const RenderSummary& sum) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  std::vector<double> weights;
  const std::vector<double> values = values_of(in, s.measure, &weights);
  const double header = 0.045 * width;
  const double panel = std::min(0.5 * width, height - header - 0.12 * width);
  const double legend_y = header + panel;
  const double legend_h = height - legend_y;
  draw_uv_panel(cr, in, values, s.measure, {0, header, 0.5 * width, panel});
  draw_surface_panel(cr, in, {0.5 * width, header, 0.5 * width, panel});
  draw_color_bar(cr, s.measure, {0, legend_y, 0.5 * width, legend_h});
  const MeasureScale sc = measure_scale(s.measure);
  draw_histogram(cr, area_histogram(values, weights, sc.hist_min, sc.hist_max, s.histogram_bins),
                 s.measure, {0.5 * width, legend_y, 0.5 * width, legend_h});
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%s max %.4g, mean %.4g  |  %d faces, %d cones, %d seam edges, %d flipped",
                s.measure == Measure::kSqrtTau ? "\u221A\u03C4" : "k", sum.measure.max,
                sum.measure.mean, sum.faces, sum.cones, sum.seam_edges, sum.flips);
  cairo_set_source_rgb(cr, 0, 0, 0);
  const double font = 0.38 * header;
  draw_text(cr, 0.01 * width, 0.42 * header, s.title, font, 0.0);
  draw_text(cr, 0.01 * width, 0.88 * header, buf, 0.85 * font, 0.0);
}

Status check_surface(cairo_surface_t* surface, const std::string& what) {
  const cairo_status_t st = cairo_surface_status(surface);
  if (st != CAIRO_STATUS_SUCCESS) {
    return make_error(ErrorCode::kIo, what + ": " + cairo_status_to_string(st));
  }
  return ok();
}

}  // namespace

Status RenderSettings::validate() const {
  if (size_px < 200 || size_px > 8000) {
    return make_error(ErrorCode::kInvalidArgument, "size_px must be in [200, 8000]");
  }
  if (histogram_bins < 1 || histogram_bins > 1000) {
    return make_error(ErrorCode::kInvalidArgument, "histogram_bins must be in [1, 1000]");
  }
  return ok();
}

const char* to_string(PictureFormat f) noexcept {
  switch (f) {
    case PictureFormat::kPng:
      return "png";
    case PictureFormat::kSvg:
      return "svg";
  }
  return "?";
}

std::optional<PictureFormat> picture_format_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return PictureFormat::kPng;
  if (ext == ".svg") return PictureFormat::kSvg;
  return std::nullopt;
}

RenderSummary summarize(const RenderInput& in, Measure measure) {
  std::vector<double> weights;
  const std::vector<double> values = values_of(in, measure, &weights);
  RenderSummary s;
  s.measure = summarize_measure(values, weights);
  s.faces = in.mesh.num_faces();
  s.flips = in.num_flips;
  s.seam_edges = in.num_seam_edges;
  s.cones = static_cast<mesh::Index>(in.cones.size());
  return s;
}

Expected<RenderSummary> render_picture(const RenderInput& in,
                                       const RenderSettings& settings,
                                       const std::string& path) {
  if (auto v = settings.validate(); !v) return v.error();
  const auto format = picture_format_of(path);
  if (!format) {
    return make_error(ErrorCode::kInvalidArgument, path + ": the picture must be .png or .svg");
  }
  const RenderSummary sum = summarize(in, settings.measure);
  const double width = settings.size_px;
  const double height = std::round(0.62 * width);
  const std::string tmp = path + ".tmp";
  cairo_surface_t* surface = nullptr;
  switch (*format) {
    case PictureFormat::kPng:
      surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, settings.size_px,
                                           static_cast<int>(height));
      break;
    case PictureFormat::kSvg:
      surface = cairo_svg_surface_create(tmp.c_str(), width, height);
      break;
  }
  Status st = check_surface(surface, tmp);
  if (st) {
    cairo_t* cr = cairo_create(surface);
    draw_picture(cr, in, settings, width, height, sum);
    cairo_destroy(cr);
    if (*format == PictureFormat::kPng) {
      const cairo_status_t w = cairo_surface_write_to_png(surface, tmp.c_str());
      if (w != CAIRO_STATUS_SUCCESS) {
        st = make_error(ErrorCode::kIo, tmp + ": " + cairo_status_to_string(w));
      }
    }
    cairo_surface_finish(surface);
    if (st) st = check_surface(surface, tmp);
  }
  cairo_surface_destroy(surface);
  if (!st) {
    std::remove(tmp.c_str());
    return st.error();
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return make_error(ErrorCode::kIo, path + ": cannot rename the picture into place");
  }
  return sum;
}

}  // namespace bdflat::cli
