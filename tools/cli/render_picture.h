// `bdflat render`'s picture of a UV map: the UV layout colored by per-face distortion on the
// paper's scale with seams and cones, the 3D surface with a checkerboard through the UVs,
// a color bar and the area-weighted histogram [CLW16 §9.1]. PNG or SVG (by the extension of
// the target), written to a temporary file and renamed over the target.
#pragma once

#include <string>

#include "kernels/expected.h"
#include "render_colormap.h"
#include "render_histogram.h"
#include "render_input.h"

namespace bdflat::cli {

struct RenderSettings {
  Measure measure = Measure::kSqrtTau;  // what the colors and the histogram show
  int size_px = 1200;                   // picture width (height = 0.62 width)
  std::string title;                    // first line of the header (e.g. the model name)
  int histogram_bins = 40;

  [[nodiscard]] Status validate() const;  // size_px in [200, 8000], histogram_bins in [1, 1000]
};

enum class PictureFormat { kPng, kSvg };
const char* to_string(PictureFormat f) noexcept;
// From the (case-insensitive) extension .png / .svg; nullopt otherwise.
std::optional<PictureFormat> picture_format_of(const std::string& path);

struct RenderSummary {
  MeasureSummary measure;  // max and area-weighted mean of settings.measure
  mesh::Index faces = 0;
  mesh::Index flips = 0;
  mesh::Index seam_edges = 0;
  mesh::Index cones = 0;
};
RenderSummary summarize(const RenderInput& in, Measure measure);

// Errors: kInvalidArgument (settings, extension), kIo (cannot write or rename).
Expected<RenderSummary> render_picture(const RenderInput& in,
                                       const RenderSettings& settings,
                                       const std::string& path);

}  // namespace bdflat::cli
