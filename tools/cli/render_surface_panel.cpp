// The 3D panel: the surface seen orthographically from a fixed direction (30 degrees
// around the vertical, 20 degrees from above), triangles painted far to near (painter's
// algorithm), each textured with a checkerboard through its UVs (a Cairo surface pattern
// whose matrix is the triangle's screen -> UV affine map) and Lambert-shaded; seams,
// boundary and cones drawn with their triangles so nearer ones hide them.
#include <algorithm>
#include <cmath>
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

// Rotated positions and their screen points, the model's x-y extent fitted to the box.
struct View {
  std::vector<mesh::Vec3> p;
  std::vector<std::array<double, 2>> screen;
};

View project(const mesh::Mesh& m, const PanelBox& box) {
  View v;
  v.p.resize(m.positions.size());
  std::transform(m.positions.begin(), m.positions.end(), v.p.begin(), view_rotate);
  std::vector<std::array<double, 2>> xy;
  for (const mesh::Tri& t : m.faces) {
    for (mesh::Index i : t)
      xy.push_back({v.p[static_cast<size_t>(i)][0], v.p[static_cast<size_t>(i)][1]});
  }
  const BoxFit fit = fit_to_box(xy, box);
  v.screen.resize(v.p.size());
  for (size_t i = 0; i < v.p.size(); ++i) v.screen[i] = fit.map(v.p[i][0], v.p[i][1]);
  return v;
}

// Far to near by centroid depth (larger z is nearer the viewer).
std::vector<size_t> far_to_near(const mesh::Mesh& m, const View& v) {
  std::vector<double> depth(m.faces.size());
  for (size_t f = 0; f < m.faces.size(); ++f) {
    for (mesh::Index i : m.faces[f]) depth[f] += v.p[static_cast<size_t>(i)][2];
  }
  std::vector<size_t> order(m.faces.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return depth[a] < depth[b]; });
  return order;
}

// Lambert factor of a headlight slightly above and left of the viewer, two-sided (open
// surfaces show both sides): 0.25 ambient + 0.75 |n . l|.
double shade(const mesh::Vec3& p0, const mesh::Vec3& p1, const mesh::Vec3& p2) {
  const mesh::Vec3 e1{p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
  const mesh::Vec3 e2{p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
  const mesh::Vec3 n{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                     e1[0] * e2[1] - e1[1] * e2[0]};
  const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  const double l_norm = std::sqrt(0.3 * 0.3 + 0.5 * 0.5 + 1.0);
  const double dot = (-0.3 * n[0] + 0.5 * n[1] + 1.0 * n[2]) / l_norm;
  return 0.25 + 0.75 * (nn > 0 ? std::abs(dot) / nn : 0.0);
}

// The checkerboard as source for one triangle: the pattern matrix maps screen points to
// checker space, A [s1 - s0, s2 - s0] = [q1 - q0, q2 - q0] / check. Flat grey where the
// screen or UV triangle is degenerate (edge-on, collapsed).
void set_checker_source(cairo_t* cr,
                        cairo_pattern_t* checker,
                        const std::array<std::array<double, 2>, 3>& s,
                        const std::array<mesh::Vec2, 3>& q,
                        double check) {
  const double sa = s[1][0] - s[0][0], sb = s[2][0] - s[0][0];
  const double sc = s[1][1] - s[0][1], sd = s[2][1] - s[0][1];
  const double sdet = sa * sd - sb * sc;
  const double qa = (q[1][0] - q[0][0]) / check, qb = (q[2][0] - q[0][0]) / check;
  const double qc = (q[1][1] - q[0][1]) / check, qd = (q[2][1] - q[0][1]) / check;
  const double qdet = qa * qd - qb * qc;
  // A = Q S^-1 with S^-1 = [[sd, -sb], [-sc, sa]] / sdet.
  cairo_matrix_t mat;
  mat.xx = (qa * sd - qb * sc) / sdet;
  mat.xy = (-qa * sb + qb * sa) / sdet;
  mat.yx = (qc * sd - qd * sc) / sdet;
  mat.yy = (-qc * sb + qd * sa) / sdet;
  mat.x0 = q[0][0] / check - mat.xx * s[0][0] - mat.xy * s[0][1];
  mat.y0 = q[0][1] / check - mat.yx * s[0][0] - mat.yy * s[0][1];
  // A sub-pixel (edge-on) screen triangle or a collapsed UV one gives a matrix that pixman's
  // 16.16 fixed-point transforms cannot hold (Cairo then fails with "out of memory"): those
  // triangles are too thin to show a checker and get flat grey.
  const double limit = 1e4;
  const bool usable = std::abs(sdet) > 1e-3 && std::abs(qdet) > 1e-18 && std::abs(mat.xx) < limit &&
                      std::abs(mat.xy) < limit && std::abs(mat.yx) < limit &&
                      std::abs(mat.yy) < limit && std::abs(mat.x0) < 1e9 && std::abs(mat.y0) < 1e9;
  if (!usable) {
    cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
    return;
  }
  cairo_pattern_set_matrix(checker, &mat);
  cairo_set_source(cr, checker);
}

}  // namespace

void draw_surface_panel(cairo_t* cr, const RenderInput& in, const PanelBox& box) {
  const mesh::Mesh& m = in.mesh;
  const View view = project(m, box);
  const BoxFit uv_fit = fit_to_box(m.uvs, box);
  const double check = uv_fit.span / kChecksAcross;
  // Lines per face: its seam and boundary halfedges; cones per vertex.
  std::vector<std::vector<std::pair<mesh::Index, bool>>> face_lines(m.faces.size());
  for (mesh::Index h : in.seam_halfedges) {
    face_lines[static_cast<size_t>(mesh::halfedge_face(h))].push_back({h, true});
  }
  for (mesh::Index h : in.boundary_halfedges) {
    face_lines[static_cast<size_t>(mesh::halfedge_face(h))].push_back({h, false});
  }
  const std::vector<double> cone_angle = cone_angles(in);
  const double unit = std::max(1.0, box.w / 600);
  cairo_pattern_t* checker = checker_pattern();
  for (size_t f : far_to_near(m, view)) {
    const mesh::Tri& t = m.faces[f];
    std::array<std::array<double, 2>, 3> s{};
    std::array<mesh::Vec2, 3> q{};
    for (size_t k = 0; k < 3; ++k) {
      s[k] = view.screen[static_cast<size_t>(t[k])];
      q[k] = m.uvs[static_cast<size_t>(m.face_uvs[f][k])];
    }
    // Filled without antialiasing: neighbouring triangles meet without hairline cracks.
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    triangle_path(cr, s);
    set_checker_source(cr, checker, s, q, check);
    cairo_fill_preserve(cr);
    const auto& p = view.p;
    cairo_set_source_rgba(cr, 0, 0, 0,
                          1 - shade(p[static_cast<size_t>(t[0])], p[static_cast<size_t>(t[1])],
                                    p[static_cast<size_t>(t[2])]));
    cairo_fill(cr);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
    for (const auto& [h, seam] : face_lines[f]) {
      const auto k = static_cast<size_t>(mesh::halfedge_corner(h));
      stroke_line(cr, s[(k + 1) % 3], s[(k + 2) % 3], seam ? kSeamColor : kBoundaryColor,
                  1.5 * unit);
    }
    for (size_t k = 0; k < 3; ++k) {
      const double angle = cone_angle[static_cast<size_t>(t[k])];
      if (angle >= 0) draw_cone_marker(cr, s[k][0], s[k][1], 3.0 * unit, angle);
    }
  }
  cairo_pattern_destroy(checker);
}

}  // namespace bdflat::cli
