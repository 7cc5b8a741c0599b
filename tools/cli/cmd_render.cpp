// `bdflat render UV.obj -o FILE.png|FILE.svg [--mesh MESH] [--measure sqrt_tau|k] [--size PX]`:
// a picture of a UV map [CLW16 §9.1 figure style] (render_picture.h). Exit codes: 0 written,
// 1 unreadable input or unwritable output, 2 usage error.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "output_check.h"
#include "render_input.h"
#include "render_picture.h"
#include "usage.h"

namespace bdflat::cli {
namespace {

constexpr const char* kUsage =
    "usage: bdflat render UV.obj -o FILE.png|FILE.svg [options]\n"
    "  Picture of a UV map: the layout colored by per-face distortion (dark blue: none, red:\n"
    "  sqrt(tau) >= 4 or k >= 0.4) with seams (magenta) and cones (white: angle < 2pi, black:\n"
    "  > 2pi), the 3D surface with a checkerboard through the UVs, a color bar and the\n"
    "  area-weighted histogram (sqrt(tau) over [1, 5], k over [0, 1)).\n"
    "  UV.obj                OBJ with 'vt' and 'f v/vt ...' (the output of bdflat param)\n"
    "  -o FILE               .png or .svg\n"
    "  --mesh MESH           take the 3D positions from this mesh (same vertices and faces)\n"
    "  --measure sqrt_tau|k  isometric sqrt(tau) = max(sigma_a, 1/sigma_b) (default) or\n"
    "                        conformal k = (sigma_a - sigma_b) / (sigma_a + sigma_b)\n"
    "  --size PX             picture width (default 1200; height 0.62 of it)\n"
    "  --title TEXT          header line (default: the UV file name)\n"
    "  --json                print the summary (max, mean, faces, cones, seams, flips) as JSON\n"
    "  Exit code: 0 written, 1 unreadable input or unwritable output, 2 usage error.\n";

int usage_error(const std::string& msg) { return cli::usage_error("render", msg); }

nlohmann::json summary_json(const RenderSummary& s, Measure m, const std::string& out) {
  auto num = [](double x) -> nlohmann::json {
    if (std::isfinite(x)) return x;
    return nullptr;
  };
  return {{"output", out},
          {"measure", to_string(m)},
          {"max", num(s.measure.max)},
          {"mean", num(s.measure.mean)},
          {"faces", s.faces},
          {"flips", s.flips},
          {"seam_edges", s.seam_edges},
          {"cones", s.cones}};
}

int run_render(const std::vector<std::string>& argv) {
  ArgSpec spec;
  spec.flags = {"--help", "-h", "--json"};
  spec.options = {"-o", "--mesh", "--measure", "--size", "--title"};
  Args a;
  std::string err;
  if (!parse_args(argv, spec, &a, &err)) return usage_error(err);
  if (a.has("--help") || a.has("-h")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (a.positional.size() != 1) return usage_error("expected exactly one UV.obj");
  const auto out = a.get("-o");
  if (!out) return usage_error("-o FILE.png|FILE.svg is required");
  if (!picture_format_of(*out))
    return usage_error("-o must end in .png or .svg (got '" + *out + "')");
  RenderSettings s;
  if (auto m = a.get("--measure")) {
    auto parsed = parse_measure(*m);
    if (!parsed) return usage_error("--measure must be sqrt_tau or k (got '" + *m + "')");
    s.measure = *parsed;
  }
  if (auto n = a.get_int("--size", &err)) s.size_px = static_cast<int>(*n);
  if (!err.empty()) return usage_error(err);
  s.title = a.get("--title").value_or(std::filesystem::path(a.positional[0]).filename().string());
  if (auto v = s.validate(); !v) {
    return usage_error(option_words(v.error().message, {{"size_px", "--size"}}));
  }

  for (const std::string& e :
       {unwritable_output(a, {"-o"}), clashing_output(a, {"-o"}, {"--mesh"})}) {
    if (!e.empty()) {
      std::fprintf(stderr, "bdflat render: %s\n", e.c_str());
      return 1;
    }
  }
  auto in = load_render_input(a.positional[0], a.get("--mesh"));
  if (!in) {
    std::fprintf(stderr, "bdflat render: %s\n", in.error().message.c_str());
    return 1;
  }
  auto sum = render_picture(*in, s, *out);
  if (!sum) {
    std::fprintf(stderr, "bdflat render: %s\n", sum.error().message.c_str());
    return 1;
  }
  if (a.has("--json")) {
    std::printf("%s\n", summary_json(*sum, s.measure, *out).dump(2).c_str());
  } else {
    std::printf("%s: %s max %.6g, mean %.6g; %d faces, %d cones, %d seam edges, %d flipped\n",
                out->c_str(), to_string(s.measure), sum->measure.max, sum->measure.mean, sum->faces,
                sum->cones, sum->seam_edges, sum->flips);
  }
  return 0;
}

const RegisterCommand kRegister(
    "render", Command{"picture of a UV map: distortion, seams, cones, checkerboard", run_render});

}  // namespace
}  // namespace bdflat::cli
