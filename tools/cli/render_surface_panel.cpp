// The 3D panel: the surface seen orthographically from a fixed direction (30 degrees
// around the vertical, 20 degrees from above), triangles painted far to near (painter's
// algorithm), each textured with a checkerboard through its UVs (a Cairo surface pattern
// whose matrix is the triangle's screen -> UV affine map) and Lambert-shaded; seams,
// boundary and cones drawn with their triangles so nearer ones hide them.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "render_panels.h"

namespace bdflat::cli {
namespace {

constexpr double kYawDeg = 30;
constexpr double kPitchDeg = 20;
constexpr double kChecksAcross = 24;  // checker squares along the longer side of the UV box

// Rotation about the vertical (y) axis, then tilt about x; the viewer looks along -z.
mesh::Vec3 view_rotate(const mesh::Vec3& p) {
  const double pi = std::acos(-1.0);
  const double a = kYawDeg * pi / 180, b = kPitchDeg * pi / 180;
  const double x1 = std::cos(a) * p[0] + std::sin(a) * p[2];
  const double z1 = -std::sin(a) * p[0] + std::cos(a) * p[2];
  const double y2 = std::cos(b) * p[1] - std::sin(b) * z1;
  const double z2 = std::sin(b) * p[1] + std::cos(b) * z1;
  return {x1, y2, z2};
}

// 2x2 checkerboard pixels, repeated: pattern space unit = one checker square.
cairo_pattern_t* checker_pattern() {
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 2, 2);
  cairo_t* c = cairo_create(img);
  cairo_set_source_rgb(c, 0.93, 0.93, 0.93);
  cairo_paint(c);
  cairo_set_source_rgb(c, 0.38, 0.38, 0.42);
  cairo_rectangle(c, 1, 0, 1, 1);
  cairo_rectangle(c, 0, 1, 1, 1);
  cairo_fill(c);
  cairo_destroy(c);
  cairo_pattern_t* pat = cairo_pattern_create_for_surface(img);
  cairo_surface_destroy(img);
  cairo_pattern_set_extend(pat, CAIRO_EXTEND_REPEAT);
  cairo_pattern_set_filter(pat, CAIRO_FILTER_NEAREST);
  return pat;
}

}  // namespace

void draw_surface_panel(cairo_t* cr, const RenderInput& in, const PanelBox& box) {
  const mesh::Mesh& m = in.mesh;
  std::vector<mesh::Vec3> p(m.positions.size());
  std::transform(m.positions.begin(), m.positions.end(), p.begin(), view_rotate);
  double lo[3], hi[3];
  std::fill(lo, lo + 3, std::numeric_limits<double>::infinity());
  std::fill(hi, hi + 3, -std::numeric_limits<double>::infinity());
  for (const mesh::Tri& t : m.faces) {
    for (mesh::Index v : t) {
      for (size_t c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], p[static_cast<size_t>(v)][c]);
        hi[c] = std::max(hi[c], p[static_cast<size_t>(v)][c]);
      }
    }
  }
  const double s = 0.94 * std::min(box.w, box.h) / std::max({hi[0] - lo[0], hi[1] - lo[1], 1e-300});
  const double cx = box.x + 0.5 * box.w, cy = box.y + 0.5 * box.h;
  const double mx = 0.5 * (lo[0] + hi[0]), my = 0.5 * (lo[1] + hi[1]);
  std::vector<std::array<double, 2>> screen(p.size());
  for (size_t v = 0; v < p.size(); ++v) {
    screen[v] = {cx + (p[v][0] - mx) * s, cy - (p[v][1] - my) * s};  // y up
  }
  double ulo[2] = {std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::infinity()};
  double uhi[2] = {-ulo[0], -ulo[1]};
  for (const mesh::Vec2& q : m.uvs) {
    for (size_t c = 0; c < 2; ++c) {
      ulo[c] = std::min(ulo[c], q[c]);
      uhi[c] = std::max(uhi[c], q[c]);
    }
  }
  const double check = std::max({uhi[0] - ulo[0], uhi[1] - ulo[1], 1e-300}) / kChecksAcross;

  // Far to near by centroid depth (larger z is nearer the viewer).
  std::vector<size_t> order(m.faces.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::vector<double> depth(m.faces.size());
  for (size_t f = 0; f < m.faces.size(); ++f) {
    const mesh::Tri& t = m.faces[f];
    depth[f] = p[static_cast<size_t>(t[0])][2] + p[static_cast<size_t>(t[1])][2] +
               p[static_cast<size_t>(t[2])][2];
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return depth[a] < depth[b]; });

  // Lines per face: its seam and boundary halfedges; cones per vertex.
  std::vector<std::vector<std::pair<mesh::Index, bool>>> face_lines(m.faces.size());
  for (mesh::Index h : in.seam_halfedges) {
    face_lines[static_cast<size_t>(mesh::halfedge_face(h))].push_back({h, true});
  }
  for (mesh::Index h : in.boundary_halfedges) {
    face_lines[static_cast<size_t>(mesh::halfedge_face(h))].push_back({h, false});
  }
  std::vector<double> cone_angle(m.positions.size(), -1.0);
  for (const RenderCone& c : in.cones) cone_angle[static_cast<size_t>(c.vertex)] = c.angle;

  const double l_norm = std::sqrt(0.3 * 0.3 + 0.5 * 0.5 + 1.0);
  const mesh::Vec3 light{-0.3 / l_norm, 0.5 / l_norm, 1.0 / l_norm};
  const double unit = std::max(1.0, box.w / 600);
  cairo_pattern_t* checker = checker_pattern();
  for (size_t f : order) {
    const mesh::Tri& t = m.faces[f];
    const mesh::Tri& tu = m.face_uvs[f];
    const auto& s0 = screen[static_cast<size_t>(t[0])];
    const auto& s1 = screen[static_cast<size_t>(t[1])];
    const auto& s2 = screen[static_cast<size_t>(t[2])];
    const mesh::Vec3& p0 = p[static_cast<size_t>(t[0])];
    const mesh::Vec3& p1 = p[static_cast<size_t>(t[1])];
    const mesh::Vec3& p2 = p[static_cast<size_t>(t[2])];
    const mesh::Vec3 e1{p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    const mesh::Vec3 e2{p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    const mesh::Vec3 n{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
    const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    const double lambert =
        nn > 0 ? std::abs(n[0] * light[0] + n[1] * light[1] + n[2] * light[2]) / nn : 0.0;
    const double shade = 0.25 + 0.75 * lambert;  // two-sided: open surfaces show both sides

    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    cairo_new_path(cr);
    cairo_move_to(cr, s0[0], s0[1]);
    cairo_line_to(cr, s1[0], s1[1]);
    cairo_line_to(cr, s2[0], s2[1]);
    cairo_close_path(cr);
    // Screen -> checker space: A [s1 - s0, s2 - s0] = [q1 - q0, q2 - q0] / check.
    const mesh::Vec2& q0 = m.uvs[static_cast<size_t>(tu[0])];
    const mesh::Vec2& q1 = m.uvs[static_cast<size_t>(tu[1])];
    const mesh::Vec2& q2 = m.uvs[static_cast<size_t>(tu[2])];
    const double sa = s1[0] - s0[0], sb = s2[0] - s0[0], sc = s1[1] - s0[1], sd = s2[1] - s0[1];
    const double sdet = sa * sd - sb * sc;
    const double qa = (q1[0] - q0[0]) / check, qb = (q2[0] - q0[0]) / check;
    const double qc = (q1[1] - q0[1]) / check, qd = (q2[1] - q0[1]) / check;
    const double qdet = qa * qd - qb * qc;
    if (std::abs(sdet) > 1e-12 && std::abs(qdet) > 1e-18) {
      // A = Q S^-1 with S^-1 = [[sd, -sb], [-sc, sa]] / sdet.
      cairo_matrix_t mat;
      mat.xx = (qa * sd - qb * sc) / sdet;
      mat.xy = (-qa * sb + qb * sa) / sdet;
      mat.yx = (qc * sd - qd * sc) / sdet;
      mat.yy = (-qc * sb + qd * sa) / sdet;
      mat.x0 = q0[0] / check - mat.xx * s0[0] - mat.xy * s0[1];
      mat.y0 = q0[1] / check - mat.yx * s0[0] - mat.yy * s0[1];
      cairo_pattern_set_matrix(checker, &mat);
      cairo_set_source(cr, checker);
    } else {
      cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
    }
    cairo_fill_preserve(cr);
    cairo_set_source_rgba(cr, 0, 0, 0, 1 - shade);
    cairo_fill(cr);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);

    for (const auto& [h, seam] : face_lines[f]) {
      const auto k = static_cast<size_t>(mesh::halfedge_corner(h));
      const auto& a = screen[static_cast<size_t>(t[(k + 1) % 3])];
      const auto& b = screen[static_cast<size_t>(t[(k + 2) % 3])];
      const Rgb& c = seam ? kSeamColor : kBoundaryColor;
      cairo_set_source_rgb(cr, c[0], c[1], c[2]);
      cairo_set_line_width(cr, 1.5 * unit);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_move_to(cr, a[0], a[1]);
      cairo_line_to(cr, b[0], b[1]);
      cairo_stroke(cr);
    }
    for (size_t k = 0; k < 3; ++k) {
      const double angle = cone_angle[static_cast<size_t>(t[k])];
      if (angle < 0) continue;
      const auto& a = screen[static_cast<size_t>(t[k])];
      draw_cone_marker(cr, a[0], a[1], 3.0 * unit, angle);
    }
  }
  cairo_pattern_destroy(checker);
}

}  // namespace bdflat::cli
